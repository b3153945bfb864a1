#pragma once
// animate's reading of a gait CSV: the columns its page draws, checked (every number finite,
// time strictly increasing, at most 64 KiB a line) and decimated to the page's frame rate, as
// the JSON the page takes. Streamed: memory grows with the frames kept, not with the file.
#include <istream>
#include <string>

namespace biped7::cli {

/// `v` as a JSON number to 6 significant digits (1e-6 relative: far below a pixel).
std::string json_number(double v);

/// The gait's columns as JSON arrays, one frame per 1/rate s of gait time and the last row;
/// `path` names the file in the one-line errors (biped7::Error, invalid input).
std::string animation_frames_json(std::istream& in, const std::string& path, double rate);

}  // namespace biped7::cli
