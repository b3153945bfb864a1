// The gait CSV writer. Rows are formatted into a stack buffer and handed to stdio in one fwrite.
// Numbers of magnitude 1e-4 to 1e15 (nearly all of a walk's) are written as printf's "%.17g"
// would (CONVENTIONS.md allows it) by exact 128-bit integer arithmetic, about four times faster
// than a shortest round-trip formatter; the rest go through fmt's compiled "{}" (Dragonbox:
// shortest round trip, locale-independent, no allocation), ~51 ns a double on this machine.
#include "biped7/gait_csv.hpp"

#include <charconv>
#include <cstdint>
#include <cstring>

#include <fmt/compile.h>
#include <fmt/format.h>

namespace biped7 {

std::vector<std::string> gait_csv_required_columns() {
  std::vector<std::string> c = {"t", "step", "phase", "support", "base_x", "base_z", "base_pitch",
                                "base_xd", "base_zd", "base_pitchd", "base_xdd", "base_zdd",
                                "base_pitchdd"};
  for (const char* j : joint_names)
    for (const char* prefix : {"q_", "qd_", "qdd_", "tau_"}) c.push_back(std::string(prefix) + j);
  for (const char* name : {"zmp_x", "zmp_z", "zmp_margin"}) c.emplace_back(name);
  for (const char* foot : {"left", "right"})
    for (const char* column : {"grf_%_x", "grf_%_z", "cop_%_x"}) {
      std::string name = column;
      name.replace(name.find('%'), 1, foot);
      c.push_back(name);
    }
  return c;
}

namespace {

__extension__ typedef unsigned __int128 u128;  // GCC and Clang; -Wpedantic otherwise objects

constexpr std::uint64_t pow10_u64(int n) noexcept {
  std::uint64_t p = 1;
  while (n-- > 0) p *= 10;
  return p;
}

// 10^p for p = 0 … 19; 10^20 (67 bits) is 10^19 · 10.
constexpr std::uint64_t pow10_table[20] = {
    pow10_u64(0),  pow10_u64(1),  pow10_u64(2),  pow10_u64(3),  pow10_u64(4),  pow10_u64(5),  pow10_u64(6),
    pow10_u64(7),  pow10_u64(8),  pow10_u64(9),  pow10_u64(10), pow10_u64(11), pow10_u64(12), pow10_u64(13),
    pow10_u64(14), pow10_u64(15), pow10_u64(16), pow10_u64(17), pow10_u64(18), pow10_u64(19)};
constexpr std::uint64_t ten16 = pow10_u64(16), ten17 = pow10_u64(17);

inline u128 pow10_u128(int p) noexcept {
  return p <= 19 ? u128(pow10_table[p]) : u128(pow10_table[19]) * 10;
}

constexpr char digit_pairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// The correctly rounded (half to even, as glibc's printf) 17-digit significand of
// m · 2^-k · 10^p, with m < 2^53, k ≤ 66 and p ≤ 20 (the product stays below 2^120).
std::uint64_t scaled_rounded(std::uint64_t m, int k, int p) noexcept {
  const u128 product = u128(m) * pow10_u128(p);
  std::uint64_t q = static_cast<std::uint64_t>(product >> k);
  const u128 rest = product & ((u128(1) << k) - 1);
  const u128 half = u128(1) << (k - 1);
  if (rest > half || (rest == half && (q & 1) != 0)) ++q;
  return q;
}

// Writes the 8 decimal digits of v < 10^8 at `out`, as two independent halves.
inline void write8(char* out, std::uint32_t v) noexcept {
  const std::uint32_t high = v / 10000, low = v % 10000;
  std::memcpy(out, digit_pairs + 2 * (high / 100), 2);
  std::memcpy(out + 2, digit_pairs + 2 * (high % 100), 2);
  std::memcpy(out + 4, digit_pairs + 2 * (low / 100), 2);
  std::memcpy(out + 6, digit_pairs + 2 * (low % 100), 2);
}

// 10^e as a double for e = −4 … 15 (the nearest double where not exact), to pick X.
constexpr double pow10_double[20] = {1e-4, 1e-3, 1e-2, 1e-1, 1e0,  1e1,  1e2,  1e3,  1e4,  1e5,
                                     1e6,  1e7,  1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15};

// printf("%.17g") for 1e-4 ≤ |value| < 1e15: fixed notation with 17 significant digits,
// trailing zeros (and a bare point) removed. Returns nullptr outside that range.
char* append_17g_fixed(char* at, double value) noexcept {
  const double magnitude = value < 0 ? -value : value;
  if (!(magnitude >= 1e-4 && magnitude < 1e15)) return nullptr;
  std::uint64_t bits;
  std::memcpy(&bits, &magnitude, sizeof bits);
  const int biased = static_cast<int>(bits >> 52);
  const std::uint64_t m = (bits & ((std::uint64_t(1) << 52) - 1)) | (std::uint64_t(1) << 52);
  const int k = 1075 - biased;  // |value| = m · 2^-k, 3 ≤ k ≤ 66 in this range
  // X = floor(log10 |value|): floor(e log10 2) for 2^e ≤ |value| < 2^(e+1) (1233 / 4096 is
  // log10 2 to 4e-5), or one more; a comparison picks it, and the digit count of the result
  // corrects it where the nearest double of 10^X misleads the comparison.
  int x = ((52 - k) * 1233 + 4096 * 8) / 4096 - 8;
  x = x < -4 ? -4 : (x > 14 ? 14 : x);
  if (x < 14 && magnitude >= pow10_double[x + 5]) ++x;
  std::uint64_t d = 0;
  for (;;) {
    d = scaled_rounded(m, k, 16 - x);
    if (d >= ten17) {
      ++x;
    } else if (d < ten16) {
      --x;
    } else {
      break;
    }
  }
  // Fixed-size copies (the caller's 32 free bytes allow them) instead of length-dependent
  // ones, which would call memmove.
  char digits[32] = {};
  digits[0] = static_cast<char>('0' + d / ten16);
  const std::uint64_t rest = d % ten16;
  write8(digits + 1, static_cast<std::uint32_t>(rest / 100000000));
  write8(digits + 9, static_cast<std::uint32_t>(rest % 100000000));
  int last = 16;  // the last significant digit after removing trailing zeros
  while (last > 0 && digits[last] == '0') --last;
  if (value < 0) *at++ = '-';
  if (x >= 0) {
    const int whole = x + 1;  // digits before the point (≤ 15)
    std::memcpy(at, digits, 16);
    at += whole;
    if (last >= whole) {
      *at = '.';
      std::memcpy(at + 1, digits + whole, 16);
      at += last + 2 - whole;
    }
  } else {
    std::memcpy(at, "0.000000", 8);  // "0." and −X − 1 zeros (X ≥ −4)
    at += 1 - x;
    std::memcpy(at, digits, 17);
    at += last + 1;
  }
  return at;
}

}  // namespace

char* append_number(char* at, double value) noexcept {
  if (value == 0) {  // also -0: no "-0"
    *at = '0';
    return at + 1;
  }
  if (char* end = append_17g_fixed(at, value)) return end;
  return fmt::format_to(at, FMT_COMPILE("{}"), value);
}

GaitCsvWriter::GaitCsvWriter(std::FILE* stream, std::vector<std::string> extra_columns)
    : stream_(stream), extra_columns_(std::move(extra_columns)), buffer_(max_row_length()) {
  std::string header;
  for (const std::string& name : gait_csv_required_columns()) header += (header.empty() ? "" : ",") + name;
  for (const std::string& name : extra_columns_) header += "," + name;
  header += "\n";
  std::fwrite(header.data(), 1, header.size(), stream_);
}

void GaitCsvWriter::write(const GaitCsvRow& row, const double* extra) {
  std::fwrite(buffer_.data(), 1, format(buffer_.data(), row, extra), stream_);
}

std::size_t GaitCsvWriter::format(char* buffer, const GaitCsvRow& row, const double* extra) const noexcept {
  char* p = buffer;
  auto number = [&p](double v) {
    p = append_number(p, v);
    *p++ = ',';
  };
  auto text = [&p](const char* word) {
    const std::size_t n = std::strlen(word);
    std::memcpy(p, word, n);
    p += n;
    *p++ = ',';
  };
  number(row.t);
  p = std::to_chars(p, p + 16, row.step).ptr;
  *p++ = ',';
  text(phase_name(row.phase));
  text(side_name(row.support));
  for (double v : row.base) number(v);
  for (double v : row.base_d) number(v);
  for (double v : row.base_dd) number(v);
  for (std::size_t j = 0; j < joint_count; ++j) {
    number(row.q[j]);
    number(row.qd[j]);
    number(row.qdd[j]);
    number(row.tau[j]);
  }
  number(row.zmp_x);
  number(row.zmp_z);
  number(row.zmp_margin);
  for (std::size_t f = 0; f < 2; ++f) {
    number(row.in_contact[f] ? row.grf_x[f] : 0.0);
    number(row.in_contact[f] ? row.grf_z[f] : 0.0);
    if (row.in_contact[f]) p = append_number(p, row.cop_x[f]);  // empty when in the air
    *p++ = ',';
  }
  for (std::size_t k = 0; k < extra_columns_.size(); ++k) number(extra[k]);
  p[-1] = '\n';  // the last separator ends the row
  return static_cast<std::size_t>(p - buffer);
}

}  // namespace biped7
