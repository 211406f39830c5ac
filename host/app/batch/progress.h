// What a batch shows while it runs, on stderr: on a terminal a progress bar
// (renders done, rate, time left) redrawn in place; otherwise — a log, a
// pipe, a scheduler's output file — one plain line per render. Failures are
// always printed with their message.
#pragma once
#include <chrono>
#include <cstdio>
#include <string>

#include "app/batch/runner.h"

namespace clshade {

enum class ProgressMode { Bar, Lines, Quiet };
ProgressMode progress_mode(const std::string& choice);  // "auto" (bar on a terminal), "bar", "lines", "quiet"

class BatchProgress : public BatchObserver {
 public:
  BatchProgress(ProgressMode mode, std::FILE* out = stderr) : mode_(mode), out_(out) {}
  void started(const BatchPlan& plan, std::size_t jobs_in_shard, std::size_t to_render) override;
  void job_done(const BatchJob& job, const JobResult& r) override;
  void sheet_done(const SheetJob& sheet, const SheetResult& r) override;
  void note(const std::string& text) override;

 private:
  void line(const std::string& text);  // above the bar, if there is one
  void draw_bar(bool force);
  std::string rate_and_eta() const;

  ProgressMode mode_;
  std::FILE* out_;
  std::size_t total_ = 0, to_render_ = 0, done_ = 0, worked_ = 0, failed_ = 0;
  std::chrono::steady_clock::time_point start_, last_draw_;
  bool bar_shown_ = false;  // the bar is on the current line
  bool bar_done_ = false;   // the final bar was drawn
};

}  // namespace clshade
