// The gait CSV writer. Rows are formatted into a stack buffer and handed to stdio in one fwrite.
// Numbers of magnitude 1e-4 to 1e15 (nearly all of a walk's) are written as printf's "%.17g"
// would (docs/conventions.md allows it) by exact integer arithmetic, one 64 × 64-bit product a
// number, and SSE2 for the digits: ~9 ns a number (BM_AppendNumber), about six times faster
// than a shortest round-trip formatter; the rest go through fmt's compiled "{}" (Dragonbox:
// shortest round trip, locale-independent, no allocation), ~51 ns a double on this machine.
#include "biped7/io/gait_csv.hpp"

#include <charconv>
#include <cstdint>
#include <cstring>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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

std::vector<std::string> gait_csv_columns() {
  std::vector<std::string> c = gait_csv_required_columns();
  c.emplace_back("cop_left_z");
  c.emplace_back("cop_right_z");
  return c;
}

std::size_t gait_csv_number_count() { return gait_csv_columns().size() - 2; }


namespace {

__extension__ typedef unsigned __int128 u128;  // GCC and Clang; -Wpedantic otherwise objects
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "digits are stored 8 at a time, the first lowest");

constexpr std::uint64_t pow5(int n) noexcept {
  std::uint64_t p = 1;
  while (n-- > 0) p *= 5;
  return p;
}

// The bits of a positive normal double, in a constant expression (std::bit_cast is C++20):
// halving and doubling are exact, and so is the scaled significand.
constexpr std::uint64_t bits_of(double x) noexcept {
  int e = 0;
  for (; x >= 2; ++e) x /= 2;
  for (; x < 1; --e) x *= 2;
  return (static_cast<std::uint64_t>(e + 1023) << 52) | static_cast<std::uint64_t>((x - 1) * 0x1p52);
}
static_assert(bits_of(1.0) == 0x3FF0000000000000 && bits_of(0.1) == 0x3FB999999999999A, "bits_of");

// 10^n as a double for n = −4 … 15 (the nearest double where not exact). Each is also the
// smallest double whose 17-digit rounding reaches 10^n (the double below each rounds below
// it: checked exactly, with rationals, for all twenty; test_gait_csv compares ±40 doubles
// around each with printf), so comparing with it gives printf's exponent X, the one after
// rounding, with no correction afterwards.
constexpr double pow10_double[20] = {1e-4, 1e-3, 1e-2, 1e-1, 1e0,  1e1,  1e2,  1e3,  1e4,  1e5,
                                     1e6,  1e7,  1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15};

// |value| is in [1e-4, 1e15) iff the bits of |value| minus fixed_lowest are below fixed_span
// (unsigned: below 1e-4 wraps around); zero, infinities and NaN fall outside too.
constexpr std::uint64_t fixed_lowest = bits_of(1e-4), fixed_span = bits_of(1e15) - bits_of(1e-4);
constexpr int lowest_biased = static_cast<int>(fixed_lowest >> 52);  // 1009; the highest is 1072

// What one binary exponent needs: in [2^e, 2^(e+1)), X = floor(log10 |value|) is x or x + 1,
// x + 1 from 10^(x+1) on. With |value| = m · 2^-k (k = 1075 − biased, 2^52 ≤ m < 2^53),
// |value| · 10^(16 − X) = m · c / 2^59 exactly for the integer c = 5^(16−X) · 2^(biased − X − 1000):
// that shift is 13 … 58 here, and c < 2^64 because the 17-digit significand m · c / 2^59 is
// below 10^17 while m ≥ 2^52. So the binary point of the one 64 × 64 product that scales the
// value always falls at bit 59, and the rounding needs only the low word.
struct Binade {
  std::uint64_t ten_bits;  // bits of the double 10^(x+1); all ones when out of range
  std::uint64_t c[2];      // c for X = x and for X = x + 1
  int x;                   // floor(e log10 2)
};

struct BinadeTable {
  Binade at[64];
  constexpr BinadeTable() noexcept : at() {
    for (int i = 0; i < 64; ++i) {
      const int biased = lowest_biased + i;
      // floor(e log10 2): 1233 / 4096 is log10 2 to 4e-5, exact for every e here; the offset
      // keeps the division's operand positive (it would round toward zero).
      const int x = ((biased - 1023) * 1233 + 4096 * 8) / 4096 - 8;
      at[i].x = x;
      at[i].ten_bits = x + 1 <= 15 ? bits_of(pow10_double[x + 5]) : ~std::uint64_t(0);
      at[i].c[0] = pow5(16 - x) << (biased - x - 1000);
      at[i].c[1] = pow5(15 - x) << (biased - x - 1001);
    }
  }
};
constexpr BinadeTable binades;

inline void store8(char* out, std::uint64_t bytes) noexcept { std::memcpy(out, &bytes, 8); }

// digits16(hi8, lo8): the 16 digits hi8 · 10^8 + lo8 (each < 10^8) as text, its first 8 and
// last 8 characters (high(), low(): the first character in the lowest byte), and `last`, the
// index 1 … 16 of the last nonzero digit in the 17 (the first, never 0, is index 0).
#if defined(__SSE2__) && !defined(BIPED7_GAIT_CSV_SCALAR)
// SSE2 (every x86-64): both halves at once, and on the vector units, so that the integer
// units go on with the next number meanwhile; the scalar version below, the same arithmetic
// in 64-bit words, takes about 1.6 times as long a number here. Per 8-digit lane: the 4 + 4
// split, then each half times 4, copied to four 16-bit lanes, and divided by 1000, 100, 10, 1
// with fixed-point reciprocals (w · 8389 >> 23 = w / 1000 for w < 10^4, and so on; the second
// multiply-high is the shift); a lane minus 10 times its left neighbour is then one digit.
struct Digits16 {
  __m128i text;
  int last;
  std::uint64_t high() const noexcept { return static_cast<std::uint64_t>(_mm_cvtsi128_si64(text)); }
  std::uint64_t low() const noexcept {
    return static_cast<std::uint64_t>(_mm_cvtsi128_si64(_mm_unpackhi_epi64(text, text)));
  }
  void store(char* out) const noexcept { _mm_storeu_si128(reinterpret_cast<__m128i*>(out), text); }
};

inline Digits16 digits16(std::uint32_t hi8, std::uint32_t lo8) noexcept {
  const __m128i v = _mm_unpacklo_epi64(_mm_cvtsi32_si128(static_cast<int>(hi8)), _mm_cvtsi32_si128(static_cast<int>(lo8)));
  const __m128i high4 = _mm_srli_epi64(_mm_mul_epu32(v, _mm_set1_epi64x(3518437209)), 45);  // / 10^4
  const __m128i low4 = _mm_sub_epi32(v, _mm_mul_epu32(high4, _mm_set1_epi64x(10000)));
  const __m128i quads = _mm_slli_epi32(_mm_or_si128(high4, _mm_slli_epi64(low4, 32)), 2);
  const __m128i spread = _mm_shufflehi_epi16(_mm_shufflelo_epi16(quads, 0xA0), 0xA0);
  const __m128i reciprocal = _mm_setr_epi16(8389, 5243, 13108, -32768, 8389, 5243, 13108, -32768);
  const __m128i shift = _mm_setr_epi16(1 << 7, 1 << 11, 1 << 13, -32768, 1 << 7, 1 << 11, 1 << 13, -32768);
  const __m128i a = _mm_mulhi_epu16(_mm_mulhi_epu16(_mm_unpacklo_epi32(spread, spread), reciprocal), shift);
  const __m128i b = _mm_mulhi_epu16(_mm_mulhi_epu16(_mm_unpackhi_epi32(spread, spread), reciprocal), shift);
  const __m128i ten = _mm_set1_epi16(10);
  const __m128i digits = _mm_packus_epi16(_mm_sub_epi16(a, _mm_slli_epi64(_mm_mullo_epi16(a, ten), 16)),
                                          _mm_sub_epi16(b, _mm_slli_epi64(_mm_mullo_epi16(b, ten), 16)));
  const unsigned zero = static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(digits, _mm_setzero_si128())));
  // A branch (most numbers do not end in 0) rather than arithmetic, so that the next
  // number's position does not wait for the digits.
  int last = 16;
  if (__builtin_expect((zero & 0x8000) != 0, 0)) {
    const unsigned nonzero = ~zero & 0xFFFF;
    last = nonzero != 0 ? 32 - __builtin_clz(nonzero) : 0;
  }
  return {_mm_add_epi8(digits, _mm_set1_epi8('0')), last};
}
#else
// The 8 decimal digits of v < 10^8 as one byte each (0 … 9), the most significant lowest:
// the two halves of 4, then the 2 + 2 of each half, then the 1 + 1 of each pair are split in
// all lanes at once by a multiply with a fixed-point reciprocal (w / 100 = w · 10486 >> 20
// for w < 43 699, w / 10 = w · 103 >> 10 for w < 179; no lane's product reaches the next).
inline std::uint64_t digits8(std::uint32_t v) noexcept {
  const std::uint64_t quads = (v / 10000) | (std::uint64_t(v % 10000) << 32);
  const std::uint64_t hundreds = ((quads * 10486) >> 20) & 0x0000007F0000007F;
  const std::uint64_t pairs = hundreds | ((quads - hundreds * 100) << 16);
  const std::uint64_t tens = ((pairs * 103) >> 10) & 0x000F000F000F000F;
  return tens | ((pairs - tens * 10) << 8);
}

struct Digits16 {
  std::uint64_t high_text, low_text;
  int last;
  std::uint64_t high() const noexcept { return high_text; }
  std::uint64_t low() const noexcept { return low_text; }
  void store(char* out) const noexcept {
    store8(out, high_text);
    store8(out + 8, low_text);
  }
};

inline Digits16 digits16(std::uint32_t hi8, std::uint32_t lo8) noexcept {
  const std::uint64_t high = digits8(hi8), low = digits8(lo8);
  int last = 16;  // the zero digits at the end are the zero bytes at the top
  if (__builtin_expect((low >> 56) == 0, 0))
    last = low != 0 ? 16 - (__builtin_clzll(low) >> 3) : (high != 0 ? 8 - (__builtin_clzll(high) >> 3) : 0);
  constexpr std::uint64_t zeros = 0x3030303030303030;  // '0' in every byte
  return {high + zeros, low + zeros, last};
}
#endif

// printf("%.17g") for 1e-4 ≤ |value| < 1e15, `bits` being those of value: fixed notation
// with 17 significant digits, trailing zeros (and a bare point) removed.
char* append_17g_fixed(char* at, std::uint64_t bits) noexcept {
  const std::uint64_t magnitude = bits & ~(std::uint64_t(1) << 63);
  const int biased = static_cast<int>(magnitude >> 52);
  const std::uint64_t m = (magnitude & ((std::uint64_t(1) << 52) - 1)) | (std::uint64_t(1) << 52);
  const Binade& binade = binades.at[biased - lowest_biased];
  const bool above = magnitude >= binade.ten_bits;  // positive doubles order as their bits
  const int x = binade.x + above;
  // d = round(|value| · 10^(16 − X)), in [10^16, 10^17) by the choice of X.
  const u128 product = u128(m) * binade.c[above];
  std::uint64_t d = static_cast<std::uint64_t>(product >> 59);
  const std::uint64_t rest = static_cast<std::uint64_t>(product) & ((std::uint64_t(1) << 59) - 1);
  // Half to even, as glibc's printf: a tie rounds up when d is odd. No branch: it would be a
  // coin toss.
  d += static_cast<std::uint64_t>(rest + (d & 1) > (std::uint64_t(1) << 58));
  const std::uint64_t upper = d / 100000000;  // d = first · 10^16 + hi8 · 10^8 + lo8
  const std::uint32_t first = static_cast<std::uint32_t>(upper / 100000000);
  const Digits16 digits = digits16(static_cast<std::uint32_t>(upper - std::uint64_t(first) * 100000000),
                                   static_cast<std::uint32_t>(d - upper * 100000000));
  // Only fixed-size stores (the caller's 32 free bytes allow them), later ones overwriting
  // earlier ones, and no read of what was just written (which would stall on store forwarding).
  *at = '-';
  at += bits >> 63;
  if (x >= 0) {
    const int whole = x + 1;  // digits before the point (1 … 15)
    at[0] = static_cast<char>('0' + first);
    digits.store(at + 1);
    // The digits from `whole` on move one place right to make room for the point.
    if (whole <= 8) {
      store8(at + whole + 1, digits.high() >> (8 * (whole - 1)));
      store8(at + 10, digits.low());
    } else {
      store8(at + whole + 1, digits.low() >> (8 * (whole - 9)));
    }
    at[whole] = '.';
    return at + (digits.last >= whole ? digits.last + 2 : whole);
  }
  store8(at, 0x3030303030302E30);  // "0.000000": "0." and −X − 1 zeros (X ≥ −4)
  at += 1 - x;
  at[0] = static_cast<char>('0' + first);
  digits.store(at + 1);
  return at + digits.last + 1;
}

// The cells of `row` in column order (docs/conventions.md): `number(v)` for a number,
// `integer(i)` for the step, `word(w)` for phase and support, `empty()` for an empty cell (the
// centre of pressure of a foot in the air). The writer and gait_csv_numbers share it, so that
// the text and the numbers cannot come to disagree on the order.
template <class Number, class Integer, class Word, class Empty>
void visit_cells(const GaitCsvRow& row, Number&& number, Integer&& integer, Word&& word, Empty&& empty) {
  number(row.t);
  integer(row.step);
  word(phase_name(row.phase));
  word(side_name(row.support));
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
    row.in_contact[f] ? number(row.cop_x[f]) : empty();
  }
  for (std::size_t f = 0; f < 2; ++f) row.in_contact[f] ? number(row.cop_z[f]) : empty();
}

}  // namespace

char* append_number(char* at, double value) noexcept {
  std::uint64_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  if ((bits & ~(std::uint64_t(1) << 63)) - fixed_lowest < fixed_span) return append_17g_fixed(at, bits);
  if (value == 0) {  // also -0: no "-0"
    *at = '0';
    return at + 1;
  }
  return fmt::format_to(at, FMT_COMPILE("{}"), value);
}

GaitCsvWriter::GaitCsvWriter(std::FILE* stream, std::vector<std::string> extra_columns)
    : stream_(stream), extra_columns_(std::move(extra_columns)), buffer_(max_row_length()) {
  std::string header;
  for (const std::string& name : gait_csv_columns()) header += (header.empty() ? "" : ",") + name;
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
  visit_cells(
      row, number,
      [&p](int i) {
        p = std::to_chars(p, p + 16, i).ptr;
        *p++ = ',';
      },
      [&p](const char* word) {
        const std::size_t n = std::strlen(word);
        std::memcpy(p, word, n);
        p += n;
        *p++ = ',';
      },
      [&p] { *p++ = ','; });
  for (std::size_t k = 0; k < extra_columns_.size(); ++k) number(extra[k]);
  p[-1] = '\n';  // the last separator ends the row
  return static_cast<std::size_t>(p - buffer);
}

void gait_csv_numbers(const GaitCsvRow& row, double* out) noexcept {
  // + 0.0 turns -0 into 0, as the text does.
  visit_cells(
      row, [&out](double v) { *out++ = v + 0.0; }, [&out](int i) { *out++ = i; }, [](const char*) {},
      [&out] { *out++ = std::numeric_limits<double>::quiet_NaN(); });
}

}  // namespace biped7
