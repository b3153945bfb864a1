#include "animation_frames.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <system_error>
#include <vector>

#include "biped7/core/error.hpp"

namespace biped7::cli {
namespace {

// The numeric columns the page draws from (docs/conventions.md names).
const std::vector<std::string> numeric_columns = {
    "t", "step", "base_x", "base_z", "base_pitch",
    "q_left_hip", "q_left_knee", "q_left_ankle", "q_right_hip", "q_right_knee", "q_right_ankle",
    "zmp_x", "zmp_z", "zmp_margin", "grf_left_z", "grf_right_z"};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (!fields.empty() && !fields.back().empty() && fields.back().back() == '\r') fields.back().pop_back();
  return fields;
}

/// One line of the CSV into `line`, at most 64 KiB (a row of `walk --detail` has about 2.5 KB):
/// a file without line ends (/dev/zero) is refused instead of read whole into memory.
bool read_line(std::istream& in, std::string& line, const std::string& path, long line_number) {
  constexpr std::size_t max_line = std::size_t(64) << 10;
  line.clear();
  for (int c; (c = in.get()) != std::char_traits<char>::eof();) {
    if (c == '\n') return true;
    if (line.size() == max_line)
      throw Error("GAIT.csv", path,
                  "GAIT.csv = " + path + ": line " + std::to_string(line_number) +
                      " is longer than a gait CSV row may be (64 KiB)");
    line += static_cast<char>(c);
  }
  return !line.empty();
}

}  // namespace

std::string json_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);  // 1e-6 relative: far below a pixel
  return buf;
}

std::string animation_frames_json(std::istream& in, const std::string& path, double rate) {
  std::string line;
  read_line(in, line, path, 1);
  const std::vector<std::string> header = split(line);
  if (header.empty() || header[0] != "t")
    throw Error("GAIT.csv", path, "GAIT.csv = " + path + ": not a gait CSV: its header row must "
                "start with t,step,phase,support (docs/conventions.md, the CSV of biped7-cli walk)");
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < header.size(); ++i) index[header[i]] = i;
  std::vector<std::string> wanted = numeric_columns;
  wanted.insert(wanted.end(), {"phase", "support"});
  for (const std::string& name : wanted)
    if (!index.count(name))
      throw Error("GAIT.csv", path, "GAIT.csv = " + path + ": column " + name + " is missing: a "
                  "gait CSV has the required columns of docs/conventions.md (biped7-cli walk)");

  std::vector<std::string> arrays(numeric_columns.size());
  std::string phase, support;
  std::vector<std::string> last_fields;
  double next = -INFINITY, previous_t = -INFINITY;
  long line_number = 1;
  std::size_t frames = 0;
  auto keep = [&](const std::vector<std::string>& f) {
    for (std::size_t c = 0; c < numeric_columns.size(); ++c) {
      const std::string& cell = f[index[numeric_columns[c]]];
      arrays[c] += (frames ? "," : "") + json_number(std::strtod(cell.c_str(), nullptr));
    }
    phase += f[index["phase"]] == "single" ? 's' : 'd';
    support += f[index["support"]] == "left" ? 'l' : 'r';
    ++frames;
  };
  bool last_kept = false;
  while (read_line(in, line, path, line_number + 1)) {
    ++line_number;
    if (line.empty() || line == "\r") continue;
    std::vector<std::string> f = split(line);
    const std::string where = "GAIT.csv = " + path + ": line " + std::to_string(line_number);
    if (f.size() != header.size())
      throw Error("GAIT.csv", path, where + " has " + std::to_string(f.size()) + " fields: the "
                  "header has " + std::to_string(header.size()));
    for (const std::string& name : numeric_columns) {
      const std::string& cell = f[index[name]];
      double v = 0;
      const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
      if (ec != std::errc() || end != cell.data() + cell.size() || !std::isfinite(v))
        throw Error("GAIT.csv", path, where + ", column " + name + " = '" + cell + "' is not a finite number");
    }
    for (const char* name : {"phase", "support"}) {
      const std::string& cell = f[index[name]];
      const bool ok = std::string(name) == "phase" ? (cell == "single" || cell == "double")
                                                   : (cell == "left" || cell == "right");
      if (!ok)
        throw Error("GAIT.csv", path, where + ", column " + name + " = '" + cell + "': valid values are " +
                    (std::string(name) == "phase" ? "single and double" : "left and right"));
    }
    const double t = std::strtod(f[index["t"]].c_str(), nullptr);
    if (!(t > previous_t))
      throw Error("GAIT.csv", path, where + ": t = " + format_value(t) + " s does not increase: "
                  "time must be strictly increasing");
    previous_t = t;
    // A millionth of a frame of slack, so that 0.06 s is not skipped for 0.060000000000000005.
    last_kept = t >= next - 1e-6 / rate;
    if (last_kept) {
      keep(f);
      next = (next == -INFINITY ? t : next) + 1 / rate;
    }
    last_fields = std::move(f);
  }
  if (frames < 2 && last_fields.empty())
    throw Error("GAIT.csv", path, "GAIT.csv = " + path + ": no sample rows: at least 2 are needed");
  if (!last_kept) keep(last_fields);  // the walk's last instant, standing still
  if (frames < 2)
    throw Error("GAIT.csv", path, "GAIT.csv = " + path + ": 1 sample row: at least 2 are needed");

  std::string json;
  for (std::size_t c = 0; c < numeric_columns.size(); ++c)
    json += "\"" + numeric_columns[c] + "\":[" + arrays[c] + "],\n";
  json += "\"phase\":\"" + phase + "\",\n\"support\":\"" + support + "\"";
  return json;
}

}  // namespace biped7::cli
