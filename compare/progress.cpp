// progress.cpp: "\r"-rewritten status line with elapsed seconds.
#include "progress.h"

#include <chrono>
#include <cstdio>
#include <unistd.h>

namespace osdm_cmp {

namespace {
double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
} // namespace

Progress::Progress(const char *what, int mode) : what_(what), t0_(now())
{
    on_ = mode > 0 || (mode < 0 && isatty(STDERR_FILENO));
}

Progress::~Progress() { done(); }

void Progress::stage(const std::string &s)
{
    if (!on_) return;
    char buf[256];
    int n = snprintf(buf, sizeof buf, "\r%s: %s (%.1f s)", what_.c_str(), s.c_str(), now() - t0_);
    size_t len = n > 0 ? (size_t)n : 0;
    fputs(buf, stderr);
    for (size_t i = len; i < lastLen_; ++i) fputc(' ', stderr);
    lastLen_ = len;
    fflush(stderr);
}

void Progress::done()
{
    if (!on_ || !lastLen_) return;
    fputc('\r', stderr);
    for (size_t i = 0; i < lastLen_; ++i) fputc(' ', stderr);
    fputc('\r', stderr);
    fflush(stderr);
    lastLen_ = 0;
}

} // namespace osdm_cmp
