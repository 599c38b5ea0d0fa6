#pragma once
/// @file prefetch_source.hpp
/// A triax or navigation source read on a thread of its own, a block ahead of the consumer: the parsing
/// of a CSV file and the engine then run on two cores.
///
/// The samples come out exactly as the wrapped source returns them, in order. Two fixed blocks of
/// `block` samples (allocated once: memory flat in the stream's length). An exception thrown by the
/// wrapped source's next() (a malformed file, an I/O error) is rethrown by next() at the same place in the
/// stream: after every sample the source returned before it. stats() are the wrapped source's, as of the
/// end of the block being consumed (so up to one block ahead during the stream; exact once next() has
/// returned false). restrict_to_windows() is forwarded, before the first next() only (the reader thread
/// starts at the first next()).

#include "auvgrav/io/formats/csv_reader.hpp"

#include <condition_variable>
#include <cstddef>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

namespace auvgrav::io {

template <typename Source, typename Sample>
class PrefetchSource : public Source {
 public:
  /// `inner` must outlive this object and not be used while it reads. @throws std::invalid_argument if block is 0.
  explicit PrefetchSource(Source& inner, std::size_t block = 4096) : inner_(inner), block_(block) {
    if (block == 0) throw std::invalid_argument("PrefetchSource: block must be > 0");
    for (Block& b : blocks_) b.samples.reserve(block);
  }
  ~PrefetchSource() override {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    if (worker_.joinable()) worker_.join();
  }
  PrefetchSource(const PrefetchSource&) = delete;
  PrefetchSource& operator=(const PrefetchSource&) = delete;

  bool next(Sample& out) override {
    for (;;) {
      if (cur_ != nullptr && pos_ < cur_->samples.size()) {
        out = cur_->samples[pos_++];
        return true;
      }
      if (cur_ != nullptr && (cur_->end || cur_->error)) {
        if (cur_->error) {
          std::exception_ptr e = cur_->error;
          cur_->error = nullptr;  // once; then the stream is at its end
          cur_->end = true;
          std::rethrow_exception(e);
        }
        return false;
      }
      take_next_block();
    }
  }

  const ReaderStats& stats() const override { return started_ ? stats_ : inner_.stats(); }

 protected:
  Source& inner() {
    if (started_) throw std::logic_error("PrefetchSource: the wrapped source is the reader thread's");
    return inner_;
  }

 private:
  struct Block {
    std::vector<Sample> samples;
    bool end = false;
    std::exception_ptr error;
    ReaderStats stats;
    bool ready = false;  // filled, not yet taken by the consumer
  };

  // Hands the consumed block back to the reader and waits for the next filled one.
  void take_next_block() {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!started_) {
      started_ = true;
      worker_ = std::thread([this] { run(); });
    }
    if (cur_ != nullptr) {
      cur_->samples.clear();
      cur_->ready = false;
      cur_ = nullptr;
      cv_.notify_all();  // the reader may be waiting for this block
    }
    Block& want = blocks_[next_index_];
    cv_.wait(lock, [&] { return want.ready; });
    next_index_ ^= 1;
    cur_ = &want;
    pos_ = 0;
    stats_ = want.stats;
  }

  void run() {
    std::size_t i = 0;
    for (;;) {
      Block& b = blocks_[i];
      {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait(lock, [&] { return stop_ || (!b.ready && &b != cur_); });
        if (stop_) return;
      }
      // b is the reader's alone until it is marked ready.
      Sample s;
      try {
        while (b.samples.size() < block_) {
          if (!inner_.next(s)) {
            b.end = true;
            break;
          }
          b.samples.push_back(s);
        }
      } catch (...) {
        b.error = std::current_exception();
      }
      b.stats = inner_.stats();
      const bool last = b.end || b.error;
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        b.ready = true;
      }
      cv_.notify_all();
      if (last) return;
      i ^= 1;
    }
  }

  Source& inner_;
  std::size_t block_;
  Block blocks_[2];
  Block* cur_ = nullptr;        // the consumer's block
  std::size_t pos_ = 0;         // next sample in cur_
  std::size_t next_index_ = 0;  // the block the consumer takes next
  ReaderStats stats_;
  bool started_ = false;
  bool stop_ = false;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::thread worker_;
};

class PrefetchTriaxSource final : public PrefetchSource<TriaxSource, TriaxSample> {
 public:
  using PrefetchSource::PrefetchSource;
  /// Forwarded to the wrapped source. @throws std::logic_error after the first next().
  bool restrict_to_windows(TimeWindows windows) override { return inner().restrict_to_windows(std::move(windows)); }
};

// (PrefetchSource<NavSource, NavSample> reads navigation the same way; no pass uses it yet: the tie pass
// measured slower with it, README, Performance, "A reader thread".)

}  // namespace auvgrav::io
