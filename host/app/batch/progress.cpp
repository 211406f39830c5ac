#include "app/batch/progress.h"

#include <unistd.h>

#include <fmt/format.h>

namespace clshade {

namespace {

using Clock = std::chrono::steady_clock;

std::string clock_time(double seconds) {
  const long s = long(seconds + 0.5);
  return s >= 3600 ? fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60) : fmt::format("{}:{:02}", s / 60, s % 60);
}

}  // namespace

ProgressMode progress_mode(const std::string& choice) {
  if (choice == "bar") return ProgressMode::Bar;
  if (choice == "lines") return ProgressMode::Lines;
  if (choice == "quiet") return ProgressMode::Quiet;
  return isatty(fileno(stderr)) ? ProgressMode::Bar : ProgressMode::Lines;
}

void BatchProgress::started(const BatchPlan& plan, std::size_t jobs_in_shard, std::size_t to_render) {
  total_ = jobs_in_shard;
  to_render_ = to_render;
  start_ = Clock::now();
  note(fmt::format("{} render(s) here of {} in the manifest: {} to render, {} already complete", jobs_in_shard,
                   plan.jobs.size(), to_render, jobs_in_shard - to_render));  // draws the bar too
}

// Renders per second over what was rendered (or failed) so far; skipped
// outputs cost nothing and would flatter it.
std::string BatchProgress::rate_and_eta() const {
  const double s = std::chrono::duration<double>(Clock::now() - start_).count();
  if (worked_ == 0 || s <= 0) return "";
  const double rate = worked_ / s;
  return fmt::format("{:.1f}/s, {} left", rate, clock_time((to_render_ - worked_) / rate));
}

void BatchProgress::job_done(const BatchJob& job, const JobResult& r) {
  ++done_;
  if (r.status != JobStatus::Skipped) ++worked_;
  bool printed = false;
  if (r.status == JobStatus::Failed) {
    ++failed_;
    line(fmt::format("[{}/{}] FAILED {}: {}", done_, total_, job.output, r.error));
    printed = true;
  } else if (mode_ == ProgressMode::Lines && r.status == JobStatus::Rendered) {
    line(fmt::format("[{}/{}] rendered {} ({:.0f} ms; {})", done_, total_, job.output, r.ms, rate_and_eta()));
  }
  draw_bar(printed || done_ == total_);
}

void BatchProgress::sheet_done(const SheetJob& sheet, const SheetResult& r) {
  if (r.status == SheetStatus::Written) note(fmt::format("contact sheet {} written ({:.0f} ms)", sheet.output, r.ms));
  if (r.status == SheetStatus::Failed || r.status == SheetStatus::Incomplete)
    line(fmt::format("contact sheet {} {}: {}", sheet.output, r.status == SheetStatus::Failed ? "FAILED" : "not made",
                     r.error));
  if (r.status == SheetStatus::Sharded)
    note(fmt::format("contact sheet {} left to an unsharded run (it needs every shard's images)", sheet.output));
}

void BatchProgress::note(const std::string& text) {
  if (mode_ == ProgressMode::Quiet) return;
  line(text);
  draw_bar(true);
}

// A line of its own; the bar, if one is drawn, is wiped first and drawn again
// below by the caller.
void BatchProgress::line(const std::string& text) {
  if (bar_shown_) std::fputs("\r\033[K", out_);
  bar_shown_ = false;
  std::fprintf(out_, "clshade batch: %s\n", text.c_str());
  std::fflush(out_);
}

// At most ten redraws a second: a fast batch must not spend its time drawing.
void BatchProgress::draw_bar(bool force) {
  if (mode_ != ProgressMode::Bar || total_ == 0 || bar_done_) return;
  const auto now = Clock::now();
  if (!force && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  constexpr int kWidth = 30;
  const int filled = int(kWidth * done_ / total_);
  const std::string rate = rate_and_eta();
  std::fprintf(out_, "\r\033[K[%s%s] %zu/%zu renders%s%s%s", std::string(filled, '#').c_str(),
               std::string(kWidth - filled, '.').c_str(), done_, total_, rate.empty() ? "" : ", ", rate.c_str(),
               failed_ ? fmt::format(", {} failed", failed_).c_str() : "");
  bar_done_ = done_ == total_;
  bar_shown_ = !bar_done_;
  if (bar_done_) std::fputc('\n', out_);
  std::fflush(out_);
}

}  // namespace clshade
