"""The exceptions of biped7, one per exit status of biped7-cli (docs/conventions.md).

Every one carries the same one-line message the CLI prints after ``biped7-cli: error:``, and
the parameter at fault and its value, so that a script can act on it.
"""


class Error(Exception):
    """A biped7 error: ``str(e)`` is the one-line message; ``parameter``, ``value`` name what."""

    status = 1

    def __init__(self, message, parameter="", value=""):
        super().__init__(message)
        self.parameter = parameter
        self.value = value


class InvalidInputError(Error, ValueError):
    """A parameter, the URDF, the YAML or an array is wrong (the CLI's exit status 3)."""

    status = 3


class InfeasibleError(Error):
    """The request is well formed but cannot be met: a step out of reach, a ZMP that no hip
    motion holds (the CLI's exit status 4)."""

    status = 4
