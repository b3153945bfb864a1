// The walk's CSV on several threads: the samples are independent (the plan is built once and
// evaluate() is const and allocation-free), so blocks of them are evaluated and formatted in
// parallel and written in order.
#include "biped7/walk_csv.hpp"

#include <algorithm>
#include <array>
#include <exception>
#include <thread>
#include <vector>

namespace biped7 {
namespace {

constexpr std::size_t block_samples = 2048;

struct Block {
  std::vector<char> text;     // formatted rows
  std::size_t length = 0;
  WalkSummary summary;
  std::exception_ptr error;
};

void run_block(const WalkEvaluator<double>& walk, const WalkTimes& times, const GaitCsvWriter& csv, bool detail,
               std::size_t begin, std::size_t end, Block& block) {
  try {
    block.length = 0;
    std::array<double, link_count * detail_columns_per_link> extra{};
    block.summary = run_walk_samples(walk, times, begin, end, [&](const WalkSample<double>& s) {
      if (detail) detail_values(walk.model(), s, extra.data());
      block.length += csv.format(block.text.data() + block.length, to_csv_row(s), detail ? extra.data() : nullptr);
    });
  } catch (...) {
    block.error = std::current_exception();
  }
}

}  // namespace

WalkSummary write_walk_csv(const WalkEvaluator<double>& walk, std::FILE* stream, bool detail, unsigned threads) {
  const WalkTimes times(walk);
  GaitCsvWriter csv(stream, detail ? detail_columns() : std::vector<std::string>{});
  threads = std::max(1u, threads);
  std::vector<Block> blocks(threads);
  for (Block& b : blocks) b.text.resize(block_samples * csv.max_row_length());
  WalkSummary summary;
  for (std::size_t first = 0; first < times.count; first += threads * block_samples) {
    std::vector<std::thread> workers;
    for (unsigned k = 1; k < threads; ++k) {
      const std::size_t begin = first + k * block_samples;
      if (begin >= times.count) break;
      workers.emplace_back(run_block, std::cref(walk), std::cref(times), std::cref(csv), detail, begin,
                           std::min(begin + block_samples, times.count), std::ref(blocks[k]));
    }
    run_block(walk, times, csv, detail, first, std::min(first + block_samples, times.count), blocks[0]);
    for (std::thread& w : workers) w.join();
    for (std::size_t k = 0; k <= workers.size(); ++k) {
      if (blocks[k].error) std::rethrow_exception(blocks[k].error);
      std::fwrite(blocks[k].text.data(), 1, blocks[k].length, stream);
      merge(summary, blocks[k].summary);
    }
  }
  finish_summary(walk, summary);
  return summary;
}

}  // namespace biped7
