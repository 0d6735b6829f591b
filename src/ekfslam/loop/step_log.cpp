#include "ekfslam/loop/step_log.hpp"

#include <algorithm>
#include <array>
#include <vector>

#include "ekfslam/core/error.hpp"

namespace ekfslam::loop {
namespace {

/// A record as 16 doubles (the node exactly: every uint32 is a double).
using Packed = std::array<double, 16>;

Packed pack(const StepRecord& r) {
  const core::Pose& a = r.T_node_cam;
  const core::Pose& b = r.T_world_cam;
  return {r.timestamp, static_cast<double>(r.node),
          a.t.x(),     a.t.y(),
          a.t.z(),     a.q[0],
          a.q[1],      a.q[2],
          a.q[3],      b.t.x(),
          b.t.y(),     b.t.z(),
          b.q[0],      b.q[1],
          b.q[2],      b.q[3]};
}

StepRecord unpack(const Packed& p) {
  StepRecord r;
  r.timestamp = p[0];
  r.node = static_cast<std::uint32_t>(p[1]);
  r.T_node_cam.t = Vec3(p[2], p[3], p[4]);
  r.T_node_cam.q = Quat(p[5], p[6], p[7], p[8]);
  r.T_world_cam.t = Vec3(p[9], p[10], p[11]);
  r.T_world_cam.q = Quat(p[12], p[13], p[14], p[15]);
  return r;
}

}  // namespace

StepLog::StepLog(Storage storage) {
  if (storage == Storage::temporary_file) {
    file_.reset(std::tmpfile());
  }
}

void StepLog::push_back(const StepRecord& record) {
  if (file_) {
    const Packed p = pack(record);
    if (std::fwrite(p.data(), sizeof(double), p.size(), file_.get()) != p.size()) {
      throw InputError("cannot write the step records to their temporary file");
    }
  } else {
    memory_.push_back(record);
  }
  ++size_;
}

void StepLog::for_each(const std::function<void(const StepRecord&)>& visit) const {
  if (!file_) {
    for (const StepRecord& r : memory_) {
      visit(r);
    }
    return;
  }
  std::FILE* f = file_.get();
  if (std::fflush(f) != 0 || std::fseek(f, 0, SEEK_SET) != 0) {
    throw InputError("cannot read back the step records' temporary file");
  }
  // Back to the end for the next record, also when `visit` throws.
  struct AtEnd {
    std::FILE* f;
    ~AtEnd() { std::fseek(f, 0, SEEK_END); }
  } at_end{f};
  constexpr std::size_t kBlock = 1024;
  std::vector<Packed> block(kBlock);
  std::size_t left = size_;
  while (left > 0) {
    const std::size_t n = std::min(left, kBlock);
    if (std::fread(block.data(), sizeof(Packed), n, f) != n) {
      throw InputError("cannot read back the step records' temporary file");
    }
    for (std::size_t i = 0; i < n; ++i) {
      visit(unpack(block[i]));
    }
    left -= n;
  }
}

}  // namespace ekfslam::loop
