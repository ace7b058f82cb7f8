#pragma once
// The phases of System::step's parallel region (system.hpp), shared by its threads: a step is
// three phases (drift, pairs, particles), each a fixed set of ranges (the particle split, the pair
// split). A thread claims its own range first, then any range still unclaimed; the thread that
// completes a phase's last range does the work between phases (a neighbour rebuild, the planes'
// motion and servo) and opens the next phase. What a range computes and where it is summed do
// not depend on which thread ran it, so the bits are those of the ranges alone.
//
// Why not barriers: when another process holds one of the cores, a thread descheduled at a
// barrier stops every thread for its scheduler slice (measured: two threads beside one busy
// process at 0.47 of one thread with libgomp's barrier, docs/benchmarks.md, 2026-12-24). Here
// the running thread takes the waiting ranges over. A thread that finds nothing to claim spins
// briefly (a quiet machine: the phases meet within microseconds), then yields its core at every
// turn.
//
// Memory order: a range's work is released by the acq_rel increment of the phase's counter; the
// thread that completes the phase has acquired every range's work, and its release of the next
// phase number is acquired by every thread that runs there.
#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>

namespace mesocontact::bulk::detail {

class StepPhases {
 public:
  static constexpr std::uint64_t kEnd = ~std::uint64_t{0};  // the phase after the last

  explicit StepPhases(int max_ranges)
      : tags_(std::make_unique<Tag[]>(static_cast<std::size_t>(max_ranges))) {}

  // The current phase (1, 2, ...; kEnd: done).
  [[nodiscard]] std::uint64_t phase() const { return phase_.load(std::memory_order_acquire); }

  // A range of phase p not yet claimed, `own` first, claimed; -1 if none is left (or p is over).
  // ranges <= max_ranges (the constructor's): System::step makes at most one range per thread.
  int claim(std::uint64_t p, int ranges, int own) {
    for (int i = 0; i < ranges; ++i) {
      const int k = (own + i) % ranges;
      std::atomic<std::uint64_t>& tag = tags_[static_cast<std::size_t>(k)].phase;
      std::uint64_t v = tag.load(std::memory_order_relaxed);
      if (v < p && tag.compare_exchange_strong(v, p, std::memory_order_acq_rel)) return k;
    }
    return -1;
  }

  // One range of the current phase done; true for the caller that completed the phase, which
  // then opens the next one (open).
  bool done(int ranges) {
    if (done_.fetch_add(1, std::memory_order_acq_rel) + 1 != ranges) return false;
    done_.store(0, std::memory_order_relaxed);
    return true;
  }
  void open(std::uint64_t next) { phase_.store(next, std::memory_order_release); }

  // Waits until the phase is no longer p; returns the new one.
  std::uint64_t wait_past(std::uint64_t p) const {
    for (unsigned turn = 0;; ++turn) {
      const std::uint64_t now = phase();
      if (now != p) return now;
      if (turn < kSpin) {
        relax();
      } else {
        std::this_thread::yield();
      }
    }
  }

 private:
  static constexpr unsigned kSpin = 2000;  // about 20-50 us of pause instructions before yielding
  static void relax() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }
  struct alignas(64) Tag {
    std::atomic<std::uint64_t> phase{0};  // the last phase that claimed this range
  };
  std::unique_ptr<Tag[]> tags_;
  alignas(64) std::atomic<std::uint64_t> phase_{1};
  alignas(64) std::atomic<int> done_{0};
};

}  // namespace mesocontact::bulk::detail
