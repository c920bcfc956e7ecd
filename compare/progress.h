// progress.h: one-line progress on stderr for long runs, shown only when asked or
// (auto) when stderr is a terminal.
#ifndef OSDM_COMPARE_PROGRESS_H
#define OSDM_COMPARE_PROGRESS_H

#include <string>

namespace osdm_cmp {

class Progress {
public:
    Progress(const char *what, int mode); // mode: -1 auto, 0 off, 1 on
    ~Progress();
    void stage(const std::string &s);
    void done();

private:
    std::string what_;
    bool on_ = false;
    double t0_ = 0;
    size_t lastLen_ = 0;
};

} // namespace osdm_cmp

#endif
