#pragma once
/// \file progress.h
/// A progress line with an ETA for commands that can run long (docs/design.md, "Progress"): on a
/// terminal one '\r'-redrawn line on stderr, e.g.
///   [contact check] 3/32 12% elapsed 4.1s, ETA 29.8s  path lines 40%
/// (the outermost phase with its count and ETA, then the innermost running phase), erased when the
/// outermost phase ends; when stderr is not a terminal (a pipe, a file, a CI log) nothing at all.
///
/// A command owns one ProgressReporter and installs it with a ProgressScope for its work; code that
/// can run long opens a ProgressPhase (RAII, nested phases allowed: the contact search's samples, each
/// a deformation with its path lines) and advances it with progress_advance(), from any number of
/// threads (TBB workers): the counts are atomic and at most one thread redraws, at most once per
/// interval. With no reporter installed (a library user, a test, a sweep cell) both are no-ops.
/// Phases are opened and closed on the command's thread only (outside parallel regions).

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <ostream>
#include <string>

#include "core/timer.h"

namespace vfsd {

/// True when stderr is a terminal and neither CI nor VFSD_NO_PROGRESS is set in the environment.
bool progress_on_terminal();

/// "0.4s", "12.0s", "3m05s", "2h07m"; "?" for a negative or non-finite value.
std::string format_duration(double seconds);

struct ProgressSettings {
  std::ostream* out = nullptr;  ///< where the line goes; nullptr: std::cerr
  bool enabled = false;         ///< false: the reporter writes nothing (callers pass progress_on_terminal())
  double delay_s = 0.5;         ///< nothing is shown before the outermost phase has run this long
  double interval_s = 0.2;      ///< at most one redraw per interval
};

class ProgressReporter {
 public:
  static constexpr int kMaxDepth = 8;  ///< deeper phases are counted into the innermost kept one

  explicit ProgressReporter(ProgressSettings settings);
  ~ProgressReporter();  ///< erases the line
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  /// Opens a phase of `total` units (< 0 counts as 0) inside the running one.
  void push(const std::string& label, std::int64_t total);
  /// Closes the innermost phase; closing the outermost erases the line.
  void pop();
  /// Replaces the innermost phase (or opens one when none is open): its count restarts.
  void phase(const std::string& label, std::int64_t total);
  /// `n` more units of the innermost phase done (thread-safe); redraws when due.
  void advance(std::int64_t n = 1);
  /// Text after the phases (e.g. the running cell); redraws when due.
  void status(const std::string& text);
  /// Redraws now (if enabled, a phase is open and the delay has passed).
  void draw();
  /// Erases the line (if one is shown); the next draw starts a new one.
  void clear();
  /// Ends the shown line with a newline, so that it stays on the terminal.
  void keep();

  /// The line's text without control characters ("" when no phase is open).
  std::string text() const;
  /// Fraction of the outermost phase done, the inner phases' fractions included (0 when none is open).
  double fraction() const;
  bool enabled() const { return settings_.enabled; }
  int depth() const { return depth_.load(std::memory_order_acquire); }
  /// The innermost phase's count (0 when none is open).
  std::int64_t done() const;

 private:
  struct Phase {
    std::string label;
    std::atomic<std::int64_t> total{0}, done{0};
  };
  void draw_locked(bool force);
  void clear_locked();
  std::string text_locked() const;
  double fraction_locked() const;

  ProgressSettings settings_;
  std::ostream* out_;
  mutable std::mutex mutex_;
  std::array<Phase, kMaxDepth> phases_;
  std::atomic<int> depth_{0};
  int pushed_ = 0;  ///< push() calls not yet popped, beyond kMaxDepth too
  std::string status_;
  Stopwatch clock_;  ///< since the outermost phase opened
  double last_draw_s_ = -1e30;
  bool shown_ = false;
};

/// Installs `reporter` as the one ProgressPhase and progress_advance() reach, until destroyed
/// (the previous one is restored and the line erased).
class ProgressScope {
 public:
  explicit ProgressScope(ProgressReporter& reporter);
  ~ProgressScope();
  ProgressScope(const ProgressScope&) = delete;
  ProgressScope& operator=(const ProgressScope&) = delete;

 private:
  ProgressReporter* previous_;
};

/// A phase of the installed reporter for its lifetime (a no-op when none is installed).
class ProgressPhase {
 public:
  ProgressPhase(const std::string& label, std::int64_t total);
  ~ProgressPhase();
  ProgressPhase(const ProgressPhase&) = delete;
  ProgressPhase& operator=(const ProgressPhase&) = delete;

 private:
  ProgressReporter* reporter_;
};

/// The installed reporter's advance(n); a no-op when none is installed.
void progress_advance(std::int64_t n);

}  // namespace vfsd
