#include "auvgrav/scenarios/threaded_sink.hpp"

#include <stdexcept>

namespace auvgrav::scenarios {

void ThreadedSink::Block::clear() {
  order.clear();
  triax.clear();
  truth.clear();
  nav.clear();
  ties.clear();
  progress.clear();
}

ThreadedSink::ThreadedSink(SimulationSink& target, std::size_t block_events, std::size_t blocks, bool nav_on_caller)
    : target_(target), block_events_(block_events), nav_on_caller_(nav_on_caller) {
  if (block_events == 0) throw std::invalid_argument("ThreadedSink: block_events must be > 0");
  if (blocks < 2) throw std::invalid_argument("ThreadedSink: blocks must be >= 2");
  for (std::size_t i = 0; i < blocks; ++i) {
    auto b = std::make_unique<Block>();
    b->order.reserve(block_events);
    b->triax.reserve(block_events);
    b->truth.reserve(block_events);
    if (!nav_on_caller) b->nav.reserve(block_events);
    free_.push_back(b.get());
    storage_.push_back(std::move(b));
  }
  current_ = free_.front();
  free_.pop_front();
  worker_ = std::thread([this] { run(); });
}

ThreadedSink::~ThreadedSink() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    drop_ = true;  // not finished (an exception is leaving the producer): what is queued is not delivered
  }
  filled_cv_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void ThreadedSink::after_push() {
  if (current_->order.size() >= block_events_) hand_over();
}

void ThreadedSink::on_triax(const TriaxSample& sample, const TruthSample& truth) {
  Block& b = *current_;
  b.order.push_back(Kind::kTriax);
  b.triax.push_back(sample);
  b.truth.push_back(truth);
  after_push();
}

void ThreadedSink::on_nav(const NavSample& sample) {
  if (nav_on_caller_) {
    target_.on_nav(sample);
    return;
  }
  Block& b = *current_;
  b.order.push_back(Kind::kNav);
  b.nav.push_back(sample);
  after_push();
}

void ThreadedSink::on_tie(const GravityTie& tie) {
  Block& b = *current_;
  b.order.push_back(Kind::kTie);
  b.ties.push_back(tie);
  after_push();
}

void ThreadedSink::on_progress(double fraction) {
  Block& b = *current_;
  b.order.push_back(Kind::kProgress);
  b.progress.push_back(fraction);
  after_push();
}

void ThreadedSink::rethrow_if_failed() {
  if (error_) std::rethrow_exception(error_);
}

void ThreadedSink::hand_over() {
  std::unique_lock<std::mutex> lock(mutex_);
  rethrow_if_failed();
  filled_.push_back(current_);
  current_ = nullptr;
  filled_cv_.notify_one();
  freed_cv_.wait(lock, [this] { return !free_.empty(); });
  current_ = free_.front();
  free_.pop_front();
  rethrow_if_failed();
}

void ThreadedSink::finish() {
  if (finished_) {
    const std::lock_guard<std::mutex> lock(mutex_);
    rethrow_if_failed();
    return;
  }
  finished_ = true;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!current_->order.empty()) {
      filled_.push_back(current_);
      current_ = nullptr;
      filled_cv_.notify_one();
    }
    // Every block back on the free list: the worker has delivered (or dropped) all of them.
    freed_cv_.wait(lock, [this] { return free_.size() + (current_ ? 1 : 0) == storage_.size(); });
    stop_ = true;
  }
  filled_cv_.notify_all();
  worker_.join();
  rethrow_if_failed();
}

void ThreadedSink::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    filled_cv_.wait(lock, [this] { return stop_ || !filled_.empty(); });
    if (filled_.empty()) return;  // stop_ and nothing left
    Block* b = filled_.front();
    filled_.pop_front();
    const bool failed = error_ || drop_;
    lock.unlock();
    if (!failed) {
      try {
        std::size_t it = 0, in = 0, ie = 0, ip = 0;
        for (const Kind k : b->order) {
          switch (k) {
            case Kind::kTriax:
              target_.on_triax(b->triax[it], b->truth[it]);
              ++it;
              break;
            case Kind::kNav:
              target_.on_nav(b->nav[in++]);
              break;
            case Kind::kTie:
              target_.on_tie(b->ties[ie++]);
              break;
            case Kind::kProgress:
              target_.on_progress(b->progress[ip++]);
              break;
          }
        }
      } catch (...) {
        lock.lock();
        error_ = std::current_exception();
        lock.unlock();
      }
    }
    b->clear();
    lock.lock();
    free_.push_back(b);
    freed_cv_.notify_all();
  }
}

}  // namespace auvgrav::scenarios
