#pragma once
// Progress of a long run: a live line on a terminal, a log line every 10 %
// otherwise (CI logs stay short).
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstddef>
#include <cstdio>
#include <string>

namespace edgetrack::apps {

class Progress {
 public:
  Progress(std::string what, std::size_t total)
      : what_(std::move(what)), total_(total), tty_(isatty(fileno(stderr)) != 0) {}
  ~Progress() { finish(); }

  void update(std::size_t done) {
    if (total_ == 0) return;
    const int pct = static_cast<int>(100 * done / total_);
    if (tty_) {
      if (pct != last_)
        std::fprintf(stderr, "\r%s: %zu/%zu (%d %%)", what_.c_str(), done, total_, pct);
    } else if (pct / 10 != last_ / 10) {
      spdlog::info("{}: {}/{} ({} %)", what_, done, total_, pct);
    }
    last_ = pct;
  }
  void finish() {
    if (tty_ && !finished_ && last_ >= 0) std::fprintf(stderr, "\n");
    finished_ = true;
  }

 private:
  std::string what_;
  std::size_t total_;
  bool tty_;
  int last_ = -1;
  bool finished_ = false;
};

}  // namespace edgetrack::apps
