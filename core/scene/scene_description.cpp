#include "core/scene/scene_description.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "core/util/error.h"

namespace envy {

namespace fs = std::filesystem;

FileStamp FileStamp::of(const std::string& path) {
    FileStamp s;
    s.path = path;
    std::error_code ec;
    const auto size = fs::file_size(path, ec);
    if (ec) return s;
    const auto time = fs::last_write_time(path, ec);
    s.size = uint64_t(size);
    s.modified = ec ? 0 : int64_t(time.time_since_epoch().count());
    return s;
}

bool withinSceneRange(const Vec3& v) {
    for (int i = 0; i < 3; ++i)
        if (!(std::abs(v[i]) <= kMaxSceneCoordinate)) return false;  // NaN fails too
    return true;
}

CameraFault cameraFault(const Camera& cam) {
    // First, so that an eye at 1e30 is not reported as the up vector's fault (its length
    // overflows).
    if (!withinSceneRange(cam.eye) || !withinSceneRange(cam.target) || !withinSceneRange(cam.up))
        return CameraFault::OutOfRange;
    const Vec3 forward = cam.target - cam.eye;
    if (glm::length(forward) < 1e-6f) return CameraFault::TargetAtEye;
    if (glm::length(cam.up) < 1e-6f) return CameraFault::ZeroUp;
    if (glm::length(glm::cross(glm::normalize(forward), glm::normalize(cam.up))) < 1e-4f)
        return CameraFault::UpAlongView;
    return CameraFault::None;
}

std::string describeCameraFault(CameraFault f) {
    switch (f) {
        case CameraFault::None:
            return "";
        case CameraFault::OutOfRange:
            return "a coordinate is beyond ±1e+18, the range the ray tracer works in";
        case CameraFault::TargetAtEye:
            return "the camera target coincides with its eye";
        case CameraFault::ZeroUp:
            return "the up vector is zero";
        case CameraFault::UpAlongView:
            return "the up vector is parallel to the viewing direction";
    }
    return "";
}

glm::mat4 ObjectDescription::toWorld(int frame) const {
    // Exactly what version 1 computed for an unanimated object: identity without a
    // transform (not a composed one, whose zeros may be −0), fit applied first.
    glm::mat4 m(1.0f);
    if (hasTransform)
        m = composeTransform(Vec3(scale.at(frame)), Vec3(rotateDeg.at(frame)), Vec3(translate.at(frame)));
    if (fit) m = m * *fit;
    return m;
}

namespace {

void widen(std::optional<KeyRange>& r, const AnimatedVec& v) {
    if (v.curve.empty()) return;
    if (!r) r = KeyRange{v.curve.firstFrame(), v.curve.lastFrame()};
    r->first = std::min(r->first, v.curve.firstFrame());
    r->last = std::max(r->last, v.curve.lastFrame());
}

/// The frames to check for a group of curves: every frame of their range, or for a very long
/// range only the key frames (at() checks each frame it makes).
std::vector<int> framesToCheck(std::initializer_list<const AnimatedVec*> props) {
    std::optional<KeyRange> r;
    for (const AnimatedVec* p : props) widen(r, *p);
    std::vector<int> frames;
    if (!r) return frames;
    if (int64_t(r->last) - r->first < SceneDescription::kCheckedFrames) {
        for (int f = r->first; f <= r->last; ++f) frames.push_back(f);
        return frames;
    }
    std::set<int> keys;
    for (const AnimatedVec* p : props)
        for (const VecKey& k : p->curve.keys()) keys.insert(k.frame);
    return std::vector<int>(keys.begin(), keys.end());
}

std::string atFrame(int frame, const std::string& what) {
    return "at frame " + std::to_string(frame) + ": " + what;
}

}  // namespace

SceneDescription::SceneDescription(std::string path, int fileVersion, CameraDescription camera,
                                   TransportSettings transport, std::vector<ObjectDescription> objects,
                                   std::vector<FileStamp> inputs)
    : path_(std::move(path)),
      fileVersion_(fileVersion),
      camera_(std::move(camera)),
      transport_(transport),
      objects_(std::move(objects)),
      inputs_(std::move(inputs)) {
    for (const AnimatedVec* v : {&camera_.eye, &camera_.target, &camera_.up, &camera_.fovYDeg})
        widen(keyRange_, *v);
    for (const ObjectDescription& o : objects_)
        for (const AnimatedVec* v : {&o.scale, &o.rotateDeg, &o.translate}) widen(keyRange_, *v);
    checkFrames();
}

std::string SceneDescription::cameraProblem(int frame, Camera* out) const {
    Camera c;
    c.eye = Vec3(camera_.eye.at(frame));
    c.target = Vec3(camera_.target.at(frame));
    c.up = Vec3(camera_.up.at(frame));
    // A smooth curve may overshoot between keys; the field of view stays in the range a key
    // may take, as graph parameters are clamped to theirs.
    c.fovYDeg = std::clamp(float(camera_.fovYDeg.at(frame).x), 0.1f, 179.0f);
    c.width = camera_.width;
    c.height = camera_.height;
    if (out) *out = c;
    const CameraFault f = cameraFault(c);
    return f == CameraFault::None ? std::string() : atFrame(frame, describeCameraFault(f));
}

std::string SceneDescription::transformProblem(const ObjectDescription& o, int frame) {
    const Vec3 s(o.scale.at(frame));
    for (int i = 0; i < 3; ++i)
        if (s[i] == 0.0f) return atFrame(frame, "the scale is zero (the object would be flat)");
    return std::string();
}

void SceneDescription::checkFrames() const {
    for (int f : framesToCheck({&camera_.eye, &camera_.target, &camera_.up, &camera_.fovYDeg}))
        if (std::string why = cameraProblem(f, nullptr); !why.empty()) throw Error(camera_.where, why);
    for (const ObjectDescription& o : objects_)
        for (int f : framesToCheck({&o.scale}))
            if (std::string why = transformProblem(o, f); !why.empty()) throw Error(o.where, why);
}

Camera SceneDescription::cameraAt(int frame) const {
    Camera c;
    if (std::string why = cameraProblem(frame, &c); !why.empty()) throw Error(camera_.where, why);
    return c;
}

Scene SceneDescription::at(int frame) const {
    Scene s;
    s.path = path_;
    s.frame = frame;
    s.description = weak_from_this().lock();  // null for a description not owned by a shared_ptr
    s.camera = cameraAt(frame);
    s.transport = transport_;
    for (const ObjectDescription& o : objects_) {
        if (std::string why = transformProblem(o, frame); !why.empty()) throw Error(o.where, why);
        const size_t first = s.positions.size();
        addMesh(s, o.name, o.mesh->positions, o.mesh->triangles, o.mesh->normals, o.toWorld(frame),
                o.material);
        // A transform may take finite vertices beyond the ray tracer's range or to infinity,
        // where Embree drops their triangles and the object vanishes without a word.
        for (size_t i = first; i < s.positions.size(); ++i)
            if (!withinSceneRange(s.positions[i])) {
                const std::string what = "the transform puts vertex " + std::to_string(i - first) +
                                         " beyond ±1e+18, the range the ray tracer works in";
                throw Error(o.where, animated() ? atFrame(frame, what) : what);
            }
    }
    return s;
}

bool SceneDescription::animated() const {
    for (const AnimatedVec* v : {&camera_.eye, &camera_.target, &camera_.up, &camera_.fovYDeg})
        if (v->animated()) return true;
    for (const ObjectDescription& o : objects_)
        if (o.scale.animated() || o.rotateDeg.animated() || o.translate.animated()) return true;
    return false;
}

bool SceneDescription::filesChanged() const {
    for (const FileStamp& s : inputs_)
        if (!(FileStamp::of(s.path) == s)) return true;
    return false;
}

}  // namespace envy
