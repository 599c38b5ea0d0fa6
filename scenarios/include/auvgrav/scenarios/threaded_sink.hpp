#pragma once
/// @file threaded_sink.hpp
/// A SimulationSink that hands the simulator's output to another sink on a thread of its own, so the
/// simulation and (say) the CSV formatting of its files run on two cores at once.
///
/// The samples are copied into fixed blocks (allocated once: bounded memory, whatever the mission
/// length); a full block goes to the worker, which calls the target's on_* in exactly the order they
/// were received. The producer waits when every block is in flight. An exception thrown by the target is
/// kept, the remaining blocks are dropped, and it is rethrown to the producer at its next hand-off and by
/// finish(): the simulation stops soon after a failing write, as without the thread.
///
/// With `nav_on_caller`, on_nav is called on the producer's thread at once (the rest on the worker), which
/// balances the two threads when the target formats the navigation too (MissionCsvWriter: the simulator
/// and the nav rows on one core, the triax and truth rows on the other). Each kind keeps its order, but
/// the order between navigation and the other kinds is no longer kept: only for a target whose on_nav
/// may run beside its other calls (one file per kind).

#include "auvgrav/scenarios/simulator.hpp"

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace auvgrav::scenarios {

class ThreadedSink final : public SimulationSink {
 public:
  /// `target` must outlive this object. `block_events` samples per block, `blocks` blocks (≥ 2).
  /// @throws std::invalid_argument if block_events is 0 or blocks < 2.
  explicit ThreadedSink(SimulationSink& target, std::size_t block_events = 4096, std::size_t blocks = 4,
                        bool nav_on_caller = false);
  /// Stops the worker (without rethrowing: call finish() to know the outcome).
  ~ThreadedSink() override;
  ThreadedSink(const ThreadedSink&) = delete;
  ThreadedSink& operator=(const ThreadedSink&) = delete;

  void on_triax(const TriaxSample& sample, const TruthSample& truth) override;
  void on_nav(const NavSample& sample) override;
  void on_tie(const GravityTie& tie) override;
  void on_progress(double fraction) override;

  /// Hands over the last block and waits until the target has received everything.
  /// @throws what the target threw, if it did.
  void finish();

 private:
  enum class Kind : std::uint8_t { kTriax, kNav, kTie, kProgress };
  struct Block {
    std::vector<Kind> order;                  // the events in arrival order
    std::vector<TriaxSample> triax;
    std::vector<TruthSample> truth;
    std::vector<NavSample> nav;
    std::vector<GravityTie> ties;             // rare: may grow
    std::vector<double> progress;             // rare: may grow
    void clear();
  };

  void after_push();  // hands the block over when full
  void hand_over();   // queues current_ and takes a free block (waits if none)
  void run();         // the worker
  void rethrow_if_failed();

  SimulationSink& target_;
  std::size_t block_events_;
  bool nav_on_caller_;
  std::vector<std::unique_ptr<Block>> storage_;
  Block* current_ = nullptr;
  std::mutex mutex_;
  std::condition_variable filled_cv_, freed_cv_;
  std::deque<Block*> filled_, free_;
  std::exception_ptr error_;
  bool stop_ = false;
  bool drop_ = false;
  bool finished_ = false;
  std::thread worker_;
};

}  // namespace auvgrav::scenarios
