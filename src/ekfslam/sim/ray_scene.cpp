#include "ekfslam/sim/ray_scene.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <limits>
#include <string>

#include "ekfslam/core/error.hpp"

namespace ekfslam::sim {

struct RayScene::Embree {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  ~Embree() {
    if (scene != nullptr) {
      rtcReleaseScene(scene);
    }
    if (device != nullptr) {
      rtcReleaseDevice(device);
    }
  }
};

namespace {

void check(RTCDevice device, const char* what) {
  const RTCError error = rtcGetDeviceError(device);
  if (error != RTC_ERROR_NONE) {
    throw Error(std::string("Embree failed to ") + what + " (error " +
                std::to_string(static_cast<int>(error)) + ")");
  }
}

constexpr std::size_t kPacketSize = 16;  // rays per rtcIntersect16
constexpr float kMinDistance = 1e-4f;    // tnear: no self-hits at the origin

/// The hit Embree reported at distance `tfar` with geometric normal `Ng` (any length).
RayHit make_hit(const Vec3& origin, const Vec3& direction, float tfar, const Vec3& Ng,
                const Material& material) {
  RayHit hit;
  hit.distance = tfar;
  hit.point = origin + hit.distance * direction;
  hit.normal = Ng.normalized();
  if (hit.normal.dot(direction) > 0.0) {
    hit.normal = -hit.normal;
  }
  hit.material = &material;
  return hit;
}

}  // namespace

RayScene::RayScene() : embree_(std::make_unique<Embree>()) {
  embree_->device = rtcNewDevice("threads=1,verbose=0");
  if (embree_->device == nullptr) {
    throw Error("Embree could not create a device");
  }
  embree_->scene = rtcNewScene(embree_->device);
  check(embree_->device, "create a scene");
}

RayScene::~RayScene() = default;
RayScene::RayScene(RayScene&&) noexcept = default;
RayScene& RayScene::operator=(RayScene&&) noexcept = default;

void RayScene::add(const TriangleMesh& mesh, const Material& material) {
  if (committed_) {
    throw Error("RayScene::add after commit");
  }
  if (mesh.triangles.empty()) {
    return;
  }
  RTCGeometry geometry = rtcNewGeometry(embree_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0,
                                                               RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                               mesh.vertices.size()));
  auto* indices = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                              3 * sizeof(unsigned), mesh.triangles.size()));
  check(embree_->device, "allocate a mesh");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      vertices[3 * i + c] = static_cast<float>(mesh.vertices[i][c]);
    }
  }
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      indices[3 * i + c] = mesh.triangles[i][c];
    }
  }
  rtcCommitGeometry(geometry);
  const unsigned id = rtcAttachGeometry(embree_->scene, geometry);
  rtcReleaseGeometry(geometry);
  check(embree_->device, "add a mesh");
  if (materials_.size() <= id) {
    materials_.resize(id + 1);
  }
  materials_[id] = material;
  triangles_ += mesh.triangles.size();
}

void RayScene::commit() {
  rtcCommitScene(embree_->scene);
  check(embree_->device, "build the scene");
  committed_ = true;
}

std::optional<RayHit> RayScene::intersect(const Vec3& origin, const Vec3& direction,
                                          double max_distance) const {
  if (!committed_) {
    throw Error("RayScene::intersect before commit");
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit query{};
  query.ray.org_x = static_cast<float>(origin.x());
  query.ray.org_y = static_cast<float>(origin.y());
  query.ray.org_z = static_cast<float>(origin.z());
  query.ray.dir_x = static_cast<float>(direction.x());
  query.ray.dir_y = static_cast<float>(direction.y());
  query.ray.dir_z = static_cast<float>(direction.z());
  query.ray.tnear = kMinDistance;
  query.ray.tfar = static_cast<float>(max_distance);
  query.ray.mask = std::numeric_limits<unsigned>::max();
  query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(embree_->scene, &context, &query);
  if (query.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
    return std::nullopt;
  }
  return make_hit(origin, direction, query.ray.tfar,
                  Vec3(query.hit.Ng_x, query.hit.Ng_y, query.hit.Ng_z),
                  materials_[query.hit.geomID]);
}

void RayScene::intersect(const Vec3& origin, std::span<const Vec3> directions, double max_distance,
                         std::span<std::optional<RayHit>> hits) const {
  if (!committed_) {
    throw Error("RayScene::intersect before commit");
  }
  if (hits.size() != directions.size()) {
    throw Error("RayScene::intersect: hits.size() != directions.size()");
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  for (std::size_t first = 0; first < directions.size(); first += kPacketSize) {
    const std::size_t count = std::min(kPacketSize, directions.size() - first);
    alignas(64) std::array<int, kPacketSize> valid{};  // −1: cast this lane, 0: skip it
    RTCRayHit16 packet{};
    for (std::size_t k = 0; k < count; ++k) {
      const Vec3& d = directions[first + k];
      if (d.isZero()) {
        continue;
      }
      valid[k] = -1;
      packet.ray.org_x[k] = static_cast<float>(origin.x());
      packet.ray.org_y[k] = static_cast<float>(origin.y());
      packet.ray.org_z[k] = static_cast<float>(origin.z());
      packet.ray.dir_x[k] = static_cast<float>(d.x());
      packet.ray.dir_y[k] = static_cast<float>(d.y());
      packet.ray.dir_z[k] = static_cast<float>(d.z());
      packet.ray.tnear[k] = kMinDistance;
      packet.ray.tfar[k] = static_cast<float>(max_distance);
      packet.ray.mask[k] = std::numeric_limits<unsigned>::max();
      packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid.data(), embree_->scene, &context, &packet);
    for (std::size_t k = 0; k < count; ++k) {
      const unsigned id = packet.hit.geomID[k];
      hits[first + k] = valid[k] == 0 || id == RTC_INVALID_GEOMETRY_ID
                            ? std::nullopt
                            : std::optional(make_hit(
                                  origin, directions[first + k], packet.ray.tfar[k],
                                  Vec3(packet.hit.Ng_x[k], packet.hit.Ng_y[k], packet.hit.Ng_z[k]),
                                  materials_[id]));
    }
  }
}

}  // namespace ekfslam::sim
