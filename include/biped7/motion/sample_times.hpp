#pragma once
/// \file sample_times.hpp
/// The output instants of a walk, a trajectory or a simulation: 0, period, 2 period, … and the
/// end of the walk, which is an instant of its own unless the last period lands on it (within
/// 1e-9 of a period, the rounding of duration / period).

#include <cmath>
#include <cstddef>

namespace biped7 {

/// The instants i · period for i = 0 … count − 2, and the walk's duration as the last.
class SampleTimes {
 public:
  SampleTimes(double period, double duration) : period_(period), duration_(duration) {
    const auto whole = static_cast<std::size_t>(std::floor(duration / period + 1e-9));
    count_ = whole + (duration - static_cast<double>(whole) * period <= 1e-9 * period ? 1 : 2);
  }

  double period() const noexcept { return period_; }      ///< [s]
  double duration() const noexcept { return duration_; }  ///< the last instant [s]
  std::size_t size() const noexcept { return count_; }    ///< number of instants

  /// Instant i [s], for i < size().
  double operator[](std::size_t i) const noexcept {
    const double t = static_cast<double>(i) * period_;
    return i + 1 >= count_ || t > duration_ ? duration_ : t;
  }

  /// The instants in order, for a range-for.
  class Iterator {
   public:
    Iterator(const SampleTimes& times, std::size_t i) noexcept : times_(&times), i_(i) {}
    double operator*() const noexcept { return (*times_)[i_]; }
    Iterator& operator++() noexcept {
      ++i_;
      return *this;
    }
    bool operator!=(const Iterator& other) const noexcept { return i_ != other.i_; }

   private:
    const SampleTimes* times_;
    std::size_t i_;
  };
  Iterator begin() const noexcept { return Iterator(*this, 0); }
  Iterator end() const noexcept { return Iterator(*this, count_); }

 private:
  double period_;
  double duration_;
  std::size_t count_ = 0;
};

}  // namespace biped7
