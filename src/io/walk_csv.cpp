// The walk's CSV on several threads: the samples are independent (the plan is built once and
// evaluate() is const and allocation-free), so blocks of them are evaluated and formatted in
// parallel and written in order.
#include "biped7/io/walk_csv.hpp"

#include <algorithm>
#include <array>
#include <deque>
#include <exception>
#include <future>
#include <vector>

namespace biped7 {
namespace {

constexpr std::size_t block_samples = 1024;

struct Block {
  std::vector<char> text;     // formatted rows
  std::size_t length = 0;
  WalkSummary summary;
  std::exception_ptr error;
};

void run_block(const WalkEvaluator<double>& walk, const SampleTimes& times, const GaitCsvWriter& csv, bool detail,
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
  const SampleTimes times = walk.plan().sample_times();
  GaitCsvWriter csv(stream, detail ? detail_columns() : std::vector<std::string>{});
  threads = std::max(1u, threads);
  // `threads` blocks are in flight on their own threads while this one writes the oldest
  // finished block and merges its summary: the workers never wait for the writing or for each
  // other (a block is ~2 ms of work). Written blocks' buffers are reused, so memory stays at
  // threads + 1 blocks.
  std::deque<std::future<Block>> in_flight;
  std::vector<std::vector<char>> spare;
  std::size_t next = 0;
  const auto launch = [&] {
    Block block;
    if (spare.empty()) {
      block.text.resize(block_samples * csv.max_row_length());
    } else {
      block.text = std::move(spare.back());
      spare.pop_back();
    }
    const std::size_t begin = next, end = std::min(next + block_samples, times.size());
    next = end;
    in_flight.push_back(std::async(std::launch::async, [&walk, &times, &csv, detail, begin, end,
                                                        b = std::move(block)]() mutable {
      run_block(walk, times, csv, detail, begin, end, b);
      return std::move(b);
    }));
  };
  WalkSummary summary;
  while (in_flight.size() < threads && next < times.size()) launch();
  while (!in_flight.empty()) {
    Block block = in_flight.front().get();
    in_flight.pop_front();
    if (block.error) std::rethrow_exception(block.error);  // the futures left wait in their destructors
    if (next < times.size()) launch();
    std::fwrite(block.text.data(), 1, block.length, stream);
    merge(summary, block.summary);
    spare.push_back(std::move(block.text));
  }
  finish_summary(walk, summary);
  return summary;
}

}  // namespace biped7
