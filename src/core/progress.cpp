#include "core/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>

namespace vfsd {

namespace {
std::atomic<ProgressReporter*> g_current{nullptr};
}  // namespace

bool progress_on_terminal() {
  return ::isatty(STDERR_FILENO) != 0 && std::getenv("CI") == nullptr && std::getenv("VFSD_NO_PROGRESS") == nullptr;
}

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char buf[32];
  const long t = std::lround(s);
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else if (t >= 60) std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else std::snprintf(buf, sizeof buf, "%.1fs", s);
  return buf;
}

ProgressReporter::ProgressReporter(ProgressSettings settings)
    : settings_(settings), out_(settings.out ? settings.out : &std::cerr) {}

ProgressReporter::~ProgressReporter() {
  ProgressReporter* self = this;
  g_current.compare_exchange_strong(self, nullptr);
  clear();
}

void ProgressReporter::push(const std::string& label, std::int64_t total) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++pushed_;
  const int d = depth_.load(std::memory_order_relaxed);
  if (d >= kMaxDepth) return;
  if (d == 0) {
    clock_.restart();
    last_draw_s_ = -1e30;
  }
  Phase& p = phases_[static_cast<std::size_t>(d)];
  p.label = label;
  p.total.store(std::max<std::int64_t>(total, 0), std::memory_order_relaxed);
  p.done.store(0, std::memory_order_relaxed);
  depth_.store(d + 1, std::memory_order_release);
  if (settings_.enabled && d > 0) draw_locked(true);  // name the inner phase now: it may run long without advancing
}

void ProgressReporter::pop() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (pushed_ == 0) return;
  --pushed_;
  if (pushed_ >= kMaxDepth) return;  // a phase that was never kept
  const int d = depth_.load(std::memory_order_relaxed) - 1;
  depth_.store(d, std::memory_order_release);
  if (d == 0) {
    clear_locked();
    status_.clear();
  }
}

void ProgressReporter::phase(const std::string& label, std::int64_t total) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const int d = depth_.load(std::memory_order_relaxed);
    if (d > 0 && pushed_ <= kMaxDepth) {
      Phase& p = phases_[static_cast<std::size_t>(d - 1)];
      p.label = label;
      p.total.store(std::max<std::int64_t>(total, 0), std::memory_order_relaxed);
      p.done.store(0, std::memory_order_relaxed);
      if (d == 1) clock_.restart();
      return;
    }
  }
  push(label, total);
}

void ProgressReporter::advance(std::int64_t n) {
  const int d = depth_.load(std::memory_order_acquire);
  if (d == 0) return;
  phases_[static_cast<std::size_t>(d - 1)].done.fetch_add(n, std::memory_order_relaxed);
  if (!settings_.enabled) return;
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);  // another thread redraws: skip
  if (lock.owns_lock()) draw_locked(false);
}

void ProgressReporter::status(const std::string& text) {
  std::lock_guard<std::mutex> lock(mutex_);
  status_ = text;
  if (settings_.enabled) draw_locked(false);
}

void ProgressReporter::draw() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (settings_.enabled) draw_locked(true);
}

void ProgressReporter::clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  clear_locked();
}

void ProgressReporter::clear_locked() {
  if (!shown_) return;
  *out_ << "\r\033[K";
  out_->flush();
  shown_ = false;
}

void ProgressReporter::keep() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!shown_) return;
  *out_ << "\n";
  out_->flush();
  shown_ = false;
}

std::int64_t ProgressReporter::done() const {
  const int d = depth_.load(std::memory_order_acquire);
  return d == 0 ? 0 : phases_[static_cast<std::size_t>(d - 1)].done.load(std::memory_order_relaxed);
}

double ProgressReporter::fraction() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return fraction_locked();
}

double ProgressReporter::fraction_locked() const {
  // From the innermost out: f = (done + f_inner) / total of each level, each clamped to [0, 1].
  double f = 0.0;
  for (int k = depth_.load(std::memory_order_acquire) - 1; k >= 0; --k) {
    const Phase& p = phases_[static_cast<std::size_t>(k)];
    const auto total = p.total.load(std::memory_order_relaxed);
    const auto done = p.done.load(std::memory_order_relaxed);
    if (total <= 0) {
      f = 1.0;
      continue;
    }
    f = std::clamp((static_cast<double>(std::min(done, total)) + (done < total ? f : 0.0)) / static_cast<double>(total),
                   0.0, 1.0);
  }
  return f;
}

std::string ProgressReporter::text() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return text_locked();
}

std::string ProgressReporter::text_locked() const {
  const int d = depth_.load(std::memory_order_acquire);
  if (d == 0) return "";
  const double elapsed = clock_.elapsed_ms() / 1000;
  const double f = fraction_locked();
  const Phase& outer = phases_[0];
  const auto total = outer.total.load(std::memory_order_relaxed);
  const auto done = outer.done.load(std::memory_order_relaxed);
  const std::string eta = f > 0.0 ? format_duration(elapsed * (1.0 - f) / f) : "?";
  std::string s = "[" + outer.label + "] " + std::to_string(done) + "/" + std::to_string(total) + " " +
                  std::to_string(static_cast<int>(100.0 * f)) + "% elapsed " + format_duration(elapsed) + ", ETA " + eta;
  if (d > 1) {
    const Phase& inner = phases_[static_cast<std::size_t>(d - 1)];
    const auto it = inner.total.load(std::memory_order_relaxed);
    const auto id = inner.done.load(std::memory_order_relaxed);
    s += "  " + inner.label + " " + std::to_string(it > 0 ? static_cast<int>(100 * std::min(id, it) / it) : 100) + "%";
  }
  if (!status_.empty()) s += "  " + status_;
  return s;
}

void ProgressReporter::draw_locked(bool force) {
  if (depth_.load(std::memory_order_acquire) == 0) return;
  const double now = clock_.elapsed_ms() / 1000;
  if (now < settings_.delay_s) return;
  if (!force && now - last_draw_s_ < settings_.interval_s) return;
  last_draw_s_ = now;
  *out_ << "\r\033[K" << text_locked();
  out_->flush();
  shown_ = true;
}

ProgressScope::ProgressScope(ProgressReporter& reporter) : previous_(g_current.exchange(&reporter)) {}

ProgressScope::~ProgressScope() {
  ProgressReporter* r = g_current.exchange(previous_);
  if (r) r->clear();
}

ProgressPhase::ProgressPhase(const std::string& label, std::int64_t total)
    : reporter_(g_current.load(std::memory_order_acquire)) {
  if (reporter_) reporter_->push(label, total);
}

ProgressPhase::~ProgressPhase() {
  if (reporter_) reporter_->pop();
}

void progress_advance(std::int64_t n) {
  if (ProgressReporter* r = g_current.load(std::memory_order_acquire)) r->advance(n);
}

}  // namespace vfsd
