// The gait CSV (gait_csv.hpp): the header is exactly docs/conventions.md's list, typed out here
// independently; every number reads back to the same double, and is exactly printf's "%.17g"
// where the fast formatter writes it; a foot in the air has zero force
// and an empty centre of pressure; extra columns follow the required ones.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "biped7/io/gait_csv.hpp"
#include "support/csv_fields.hpp"

namespace biped7 {
namespace {

using testing::split_csv_line;

std::string written(const std::vector<GaitCsvRow>& rows, std::vector<std::string> extra = {},
                    const std::vector<double>& extra_values = {}) {
  char* data = nullptr;
  std::size_t size = 0;
  std::FILE* memory = open_memstream(&data, &size);
  {
    GaitCsvWriter writer(memory, std::move(extra));
    for (const GaitCsvRow& row : rows) writer.write(row, extra_values.empty() ? nullptr : extra_values.data());
  }
  std::fclose(memory);
  std::string text(data, size);
  std::free(data);
  return text;
}

TEST(GaitCsv, HeaderIsTheConventionsList) {
  const std::string expected =
      "t,step,phase,support,base_x,base_z,base_pitch,base_xd,base_zd,base_pitchd,base_xdd,base_zdd,"
      "base_pitchdd,"
      "q_left_hip,qd_left_hip,qdd_left_hip,tau_left_hip,q_left_knee,qd_left_knee,qdd_left_knee,tau_left_knee,"
      "q_left_ankle,qd_left_ankle,qdd_left_ankle,tau_left_ankle,q_right_hip,qd_right_hip,qdd_right_hip,"
      "tau_right_hip,q_right_knee,qd_right_knee,qdd_right_knee,tau_right_knee,q_right_ankle,qd_right_ankle,"
      "qdd_right_ankle,tau_right_ankle,"
      "zmp_x,zmp_z,zmp_margin,grf_left_x,grf_left_z,cop_left_x,grf_right_x,grf_right_z,cop_right_x";
  // biped7 writes both feet's centre-of-pressure heights next, in every file.
  const std::string text = written({});
  EXPECT_EQ(text, expected + ",cop_left_z,cop_right_z\n");
  std::string joined;
  for (const std::string& c : gait_csv_required_columns()) joined += (joined.empty() ? "" : ",") + c;
  EXPECT_EQ(joined, expected);
  EXPECT_EQ(gait_csv_columns().size(), 48u);
}

TEST(GaitCsv, NumbersReadBackExactly) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  GaitCsvRow row;
  row.t = 0.1 + 0.2;
  row.step = 3;
  row.phase = Phase::single_support;
  row.support = Side::left;
  std::vector<double> values;
  auto fill = [&](double& v) { v = u(rng) / 7.0; };
  for (auto* a : {&row.base, &row.base_d, &row.base_dd}) for (double& v : *a) fill(v);
  for (auto* a : {&row.q, &row.qd, &row.qdd, &row.tau}) for (double& v : *a) fill(v);
  fill(row.zmp_x); fill(row.zmp_z); fill(row.zmp_margin);
  row.in_contact = {true, true};
  for (std::size_t f = 0; f < 2; ++f) {
    fill(row.grf_x[f]);
    fill(row.grf_z[f]);
    fill(row.cop_x[f]);
    fill(row.cop_z[f]);
  }
  const std::string text = written({row});
  const std::string line = text.substr(text.find('\n') + 1, text.size() - text.find('\n') - 2);
  const std::vector<std::string> f = split_csv_line(line);
  ASSERT_EQ(f.size(), gait_csv_columns().size());
  EXPECT_EQ(f[0], "0.30000000000000004");
  EXPECT_EQ(f[1], "3");
  EXPECT_EQ(f[2], "single");
  EXPECT_EQ(f[3], "left");
  std::vector<double> expect;
  for (auto* a : {&row.base, &row.base_d, &row.base_dd}) expect.insert(expect.end(), a->begin(), a->end());
  for (std::size_t j = 0; j < joint_count; ++j)
    for (double v : {row.q[j], row.qd[j], row.qdd[j], row.tau[j]}) expect.push_back(v);
  for (double v : {row.zmp_x, row.zmp_z, row.zmp_margin}) expect.push_back(v);
  for (std::size_t s = 0; s < 2; ++s)
    for (double v : {row.grf_x[s], row.grf_z[s], row.cop_x[s]}) expect.push_back(v);
  for (double v : row.cop_z) expect.push_back(v);
  for (std::size_t k = 0; k < expect.size(); ++k)
    EXPECT_EQ(std::strtod(f[4 + k].c_str(), nullptr), expect[k]) << "column " << 4 + k;
}

std::string number_text(double v) {
  char buffer[40];
  return std::string(buffer, append_number(buffer, v));
}

std::string printf_17g(double v) {
  char buffer[40];
  const int n = std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return std::string(buffer, static_cast<std::size_t>(n));
}

TEST(GaitCsv, NumbersAreExactlyPrintf17gInTheirRangeAndRoundTripEverywhere) {
  // The witness is glibc's printf, which rounds exactly: the fast integer path must agree with
  // it character for character over its whole range, log-uniformly sampled, and at the edges.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> decade(-4.0, 15.0);
  std::vector<double> values;
  for (int i = 0; i < 200000; ++i) {
    const double v = std::pow(10.0, decade(rng));
    values.push_back(i % 2 == 0 ? v : -v);
  }
  for (int e = -4; e <= 15; ++e) {
    const double p = std::pow(10.0, e);
    for (double v : {p, std::nextafter(p, 0.0), std::nextafter(p, 1e300), 0.5 * p, 9.999999999999999 * p}) values.push_back(v);
  }
  for (double v : {0.1, 0.2, 0.3, 0.1 + 0.2, 1.0, 2.0, 0.001, 123456789012345.6, 999999999999999.9, 0.00012345,
                   std::ldexp(1.0, -13), std::ldexp(1.0, 49), 1.0 / 3.0})
    values.push_back(v);
  int compared = 0;
  for (double v : values) {
    const std::string text = number_text(v);
    ASSERT_EQ(std::strtod(text.c_str(), nullptr), v) << text;
    const double a = std::abs(v);
    if (a >= 1e-4 && a < 1e15) {
      ASSERT_EQ(text, printf_17g(v));
      ++compared;
    }
  }
  EXPECT_GT(compared, 200000);
  // Outside it, the shortest round-trip text (any full-precision form is allowed).
  for (double v : {1e-300, 4.9e-324, -2.5e-17, 1e-5, 1e15, 3e200, -1.7976931348623157e308}) {
    const std::string text = number_text(v);
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), v) << text;
  }
  EXPECT_EQ(number_text(0.0), "0");
  EXPECT_EQ(number_text(-0.0), "0");
  EXPECT_EQ(number_text(0.5), "0.5");
  EXPECT_EQ(number_text(-1234.0), "-1234");
  EXPECT_EQ(number_text(0.1), "0.10000000000000001");  // as %.17g writes it
}

TEST(GaitCsv, NumbersAreExactlyPrintf17gAtTheFormattersEdges) {
  // The cases that reach each branch of the integer path: the choice of the exponent at and
  // around every power of ten and every binary exponent of the range, the half-to-even
  // rounding, 17-digit carries, the point at each of the 15 places, and the trailing zeros
  // of every length, each with both signs.
  std::vector<double> values;
  auto neighbours = [&values](double v, int n) {
    double below = v, above = v;
    for (int i = 0; i < n; ++i) {
      below = std::nextafter(below, 0.0);
      above = std::nextafter(above, 1e300);
      values.push_back(below);
      values.push_back(above);
    }
    values.push_back(v);
  };
  for (int e = -4; e <= 15; ++e) {
    const double p = std::pow(10.0, e);
    neighbours(p, 40);
    neighbours(9.9999999999999995 * p, 4);  // 17 nines, and where they carry into 10^(e+1)
    neighbours(9.99999999999999999 * p, 4);
    for (int k = 1; k <= 9; ++k) values.push_back(k * p);  // 16 trailing zeros
  }
  values.push_back(9.99999999999999999e5);
  for (int e = -14; e <= 50; ++e) neighbours(std::ldexp(1.0, e), 4);  // each binary exponent's ends
  // Ties: doubles whose exact decimal expansion has 18 significant digits, the last a 5, so
  // that only half to even decides the 17th (an odd one rounds up, an even one stays).
  std::mt19937_64 rng(11);
  int ties = 0;
  for (int j = 3; j <= 40; ++j)
    for (int tries = 0; tries < 20000 && ties < 25 * (j - 2); ++tries) {
      const int mantissa_bits = 1 + static_cast<int>(rng() % 53);
      const std::uint64_t a = (rng() >> (64 - mantissa_bits)) | 1;
      const double v = std::ldexp(static_cast<double>(a), -j);
      char exact[80];
      std::snprintf(exact, sizeof exact, "%.40e", v);  // d.ddd…e±x, exact for these
      std::string mantissa(exact, std::strchr(exact, 'e'));
      mantissa.erase(mantissa.find_last_not_of('0') + 1);
      if (mantissa.size() != 19 || mantissa.back() != '5' || !(v >= 1e-4 && v < 1e15)) continue;
      values.push_back(v);
      ++ties;
    }
  EXPECT_GT(ties, 400);
  // Every length of trailing zeros, and the point at each place (1 … 15 digits before it).
  for (int whole = 1; whole <= 15; ++whole)
    for (int fraction = 0; fraction <= 17 - whole; ++fraction) {
      std::string text = "1";
      for (int i = 1; i < whole; ++i) text += static_cast<char>('0' + i % 10);
      text += '.';
      for (int i = 0; i < fraction; ++i) text += static_cast<char>('1' + i % 9);
      values.push_back(std::strtod(text.c_str(), nullptr));
    }
  for (int zeros = 0; zeros <= 3; ++zeros)
    for (int digits = 1; digits <= 17; ++digits) {
      std::string text = "0.";
      text.append(static_cast<std::size_t>(zeros), '0');
      for (int i = 0; i < digits; ++i) text += static_cast<char>('1' + (i * 7) % 9);
      values.push_back(std::strtod(text.c_str(), nullptr));
    }
  for (double v : {0.5, 0.25, 0.125, 0.001, 0.002, 0.0001, 0.1 + 0.2, 1.0 / 3.0, 2.0 / 3.0, 100.0, 800.0,
                   123456789012345.0, 999999999999999.875, 99999999.999999985, 0.00010000000000000001})
    values.push_back(v);
  int compared = 0;
  for (double magnitude : values)
    for (double v : {magnitude, -magnitude}) {
      const double a = std::abs(v);
      if (!(a >= 1e-4 && a < 1e15)) continue;
      ASSERT_EQ(number_text(v), printf_17g(v)) << std::hexfloat << v;
      ++compared;
    }
  EXPECT_GT(compared, 6000);
  // Outside the range, fmt's shortest round trip: subnormal, tiny, huge, just outside the edges.
  for (double v : {4.9e-324, 2.2250738585072009e-308, 2.2250738585072014e-308, 1e-300, 1e-200, 9.9999999999999991e-5,
                   std::nextafter(1e-4, 0.0), 1e15, std::nextafter(1e15, 1e300), 1e16, 1e100, 1.7976931348623157e308})
    for (double s : {v, -v}) {
      const std::string text = number_text(s);
      EXPECT_EQ(std::strtod(text.c_str(), nullptr), s) << text;
      EXPECT_LE(text.size(), 24u) << text;  // the shortest form, not 17 digits padded out
    }
  EXPECT_EQ(number_text(-4.9e-324), "-5e-324");
  EXPECT_EQ(number_text(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(number_text(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(number_text(std::nan("")), "nan");
  EXPECT_EQ(number_text(-800.0), "-800");
  EXPECT_EQ(number_text(-0.001), "-0.001");
  EXPECT_EQ(number_text(123456789012345.0), "123456789012345");
}

TEST(GaitCsv, FootInTheAirHasNoForceAndAnEmptyCentreOfPressure) {
  GaitCsvRow row;
  row.in_contact = {true, false};
  row.grf_x = {1.5, 99};
  row.grf_z = {800, 99};
  row.cop_x = {0.1, 99};
  row.cop_z = {0.25, 99};
  row.base[0] = -0.0;
  const std::string text = written({row});
  const std::vector<std::string> f =
      split_csv_line(text.substr(text.find('\n') + 1, text.size() - text.find('\n') - 2));
  ASSERT_EQ(f.size(), 48u);
  EXPECT_EQ(f[4], "0");  // no "-0"
  EXPECT_EQ(f[40], "1.5");
  EXPECT_EQ(f[41], "800");
  EXPECT_EQ(f[42], "0.10000000000000001");  // %.17g
  EXPECT_EQ(f[43], "0");
  EXPECT_EQ(f[44], "0");
  EXPECT_EQ(f[45], "");
  EXPECT_EQ(f[46], "0.25");
  EXPECT_EQ(f[47], "");
}

// The numbers without the text are the text read back: the same bits in every column (+0 for
// -0, NaN for an empty cell), for rows with both feet down and with one in the air.
TEST(GaitCsv, NumbersWithoutTheTextAreTheTextReadBack) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  for (const bool both_down : {true, false}) {
    GaitCsvRow row;
    row.t = 1.25;
    row.step = 2;
    auto fill = [&](double& v) { v = u(rng) / 3.0; };
    for (auto* a : {&row.base, &row.base_d, &row.base_dd}) for (double& v : *a) fill(v);
    for (auto* a : {&row.q, &row.qd, &row.qdd, &row.tau}) for (double& v : *a) fill(v);
    fill(row.zmp_x); fill(row.zmp_z); fill(row.zmp_margin);
    for (auto* a : {&row.grf_x, &row.grf_z, &row.cop_x, &row.cop_z}) for (double& v : *a) fill(v);
    row.base_d[1] = -0.0;
    row.in_contact = {true, both_down};
    const std::string text = written({row});
    const std::vector<std::string> f =
        split_csv_line(text.substr(text.find('\n') + 1, text.size() - text.find('\n') - 2));
    std::vector<double> numbers(gait_csv_number_count());
    gait_csv_numbers(row, numbers.data());
    testing::expect_fields_read_back_to(f, numbers, gait_csv_columns());
  }
}

TEST(GaitCsv, ExtraColumnsFollowTheRequiredOnes) {
  std::vector<std::string> names;
  std::vector<double> values;
  for (int k = 0; k < 300; ++k) {  // more than one buffer's worth
    names.push_back("extra_" + std::to_string(k));
    values.push_back(k * 0.25);
  }
  GaitCsvRow row;
  const std::string text = written({row, row}, names, values);
  const std::string header = text.substr(0, text.find('\n'));
  EXPECT_EQ(split_csv_line(header).size(), 48u + 300u);
  EXPECT_EQ(split_csv_line(header)[48], "extra_0");
  std::stringstream in(text);
  std::string line;
  std::getline(in, line);
  int rows = 0;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split_csv_line(line);
    ASSERT_EQ(f.size(), 348u);
    EXPECT_EQ(f[48 + 299], "74.75");
    ++rows;
  }
  EXPECT_EQ(rows, 2);
}

}  // namespace
}  // namespace biped7
