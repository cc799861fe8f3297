#pragma once
/// \file A scene file read once and evaluated at any frame (docs/scene-format.md, "Animation").
///
/// Loading is two-stage, so that rendering a frame range reads each file once:
/// loadSceneDescription() (scene_loader.h) parses the file, upgrades an old version, checks
/// every key, reads the meshes and tessellates the shapes — the frame-independent and
/// expensive part — and keeps the keyframe curves of the camera and of the object
/// transforms. SceneDescription::at(frame) then evaluates the curves and flattens every object
/// to world space (milliseconds, even for the 75k-triangle bunny).
///
/// Two frames where nothing moves give equal scenes, so equal Scene::contentHash() values and
/// one shared transport cache: a static scene is precomputed once for a whole frame range.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/scene/keyframes.h"
#include "core/scene/primitives.h"
#include "core/scene/scene.h"

namespace envy {

/// Frames first..last, inclusive.
struct KeyRange {
    int first = 0;
    int last = 0;
    bool operator==(const KeyRange&) const = default;
};

/// The camera of a scene file: keyframeable eye, target, up and field of view (degrees, in
/// x); the image size is fixed (one transport has one size).
struct CameraDescription {
    AnimatedVec eye, target, up, fovYDeg;
    int width = 256;
    int height = 256;
    std::string where;  ///< "FILE: /camera/keyframes", for problems found at a frame
};

/// An object of a scene file, in object space, with its keyframeable transform.
struct ObjectDescription {
    std::string name;
    /// Object-space mesh; shapes carry their analytic normals, meshes read from files none
    /// (smooth normals are computed in world space at each frame, see addMesh()).
    std::shared_ptr<const ShapeMesh> mesh;
    Material material;
    std::optional<glm::mat4> fit;  ///< the "fit" normalisation, applied before the transform
    bool hasTransform = false;     ///< a "transform" is given (else the object is in world space)
    AnimatedVec scale{glm::dvec3(1.0), {}}, rotateDeg, translate;
    std::string where;  ///< "FILE: /objects/i/transform/keyframes", for problems found at a frame

    /// Object to world at \p frame: translate · rotate · scale · fit (unchecked).
    glm::mat4 toWorld(int frame) const;
};

/// A file read and its size and modification time at that moment.
struct FileStamp {
    std::string path;
    uint64_t size = 0;
    int64_t modified = 0;
    /// The stamp of \p path now (size 0 and time 0 if it cannot be read).
    static FileStamp of(const std::string& path);
    bool operator==(const FileStamp&) const = default;
};

/// A parsed, checked scene file. Immutable; share it through std::shared_ptr (the loader
/// makes it so), and Scene::description of every scene it makes points back to it.
class SceneDescription : public std::enable_shared_from_this<SceneDescription> {
public:
    /// Checks the animation at every frame of its key range (an up vector that turns parallel
    /// to the view, a scale that passes through zero) and throws envy::Error naming the
    /// keyframes and the frame. Key ranges longer than kCheckedFrames frames are checked at
    /// their keys here and at every frame by at().
    SceneDescription(std::string path, int fileVersion, CameraDescription camera, TransportSettings transport,
                     std::vector<ObjectDescription> objects, std::vector<FileStamp> inputs);

    static constexpr int kCheckedFrames = 100000;

    /// The scene at \p frame (any integer: values hold outside the keys). Throws envy::Error
    /// if the animation is degenerate at that frame (see the constructor).
    Scene at(int frame) const;
    /// The camera at \p frame, checked as at() does.
    Camera cameraAt(int frame) const;

    /// Whether any frame differs from another (some keyframed value changes).
    bool animated() const;
    /// First and last keyframe of the file (nothing if it has no keyframes). Frames outside
    /// it equal its first or last frame.
    std::optional<KeyRange> keyRange() const { return keyRange_; }

    const std::string& path() const { return path_; }
    /// The version the file was written in (older versions are upgraded when read).
    int fileVersion() const { return fileVersion_; }
    const CameraDescription& camera() const { return camera_; }
    const TransportSettings& transport() const { return transport_; }
    const std::vector<ObjectDescription>& objects() const { return objects_; }
    /// The scene file and the mesh files, as they were when read.
    const std::vector<FileStamp>& inputs() const { return inputs_; }
    /// Whether a file read has changed on disk since (its size or modification time).
    bool filesChanged() const;

private:
    /// "" if the camera at \p frame is usable, else why not; \p cam receives it.
    std::string cameraProblem(int frame, Camera* cam) const;
    /// "" if object \p o's transform at \p frame is usable, else why not.
    static std::string transformProblem(const ObjectDescription& o, int frame);
    void checkFrames() const;

    std::string path_;
    int fileVersion_;
    CameraDescription camera_;
    TransportSettings transport_;
    std::vector<ObjectDescription> objects_;
    std::vector<FileStamp> inputs_;
    std::optional<KeyRange> keyRange_;
};

/// The largest world-space coordinate a scene may have. Embree traces only rays whose origin
/// and direction components are within ±1.844e18 (its FLT_LARGE; beyond, its ray.valid()
/// assertion aborts), so cameras and vertices stay within ±1e18, far from float overflow.
constexpr float kMaxSceneCoordinate = 1e18f;
/// Whether every component of \p v is finite and within ±kMaxSceneCoordinate.
bool withinSceneRange(const Vec3& v);

/// What keeps a camera from imaging anything.
enum class CameraFault { None, OutOfRange, TargetAtEye, ZeroUp, UpAlongView };
/// The first fault of \p cam: a coordinate beyond kMaxSceneCoordinate, its target at its
/// eye, a zero up vector, or up along the view.
CameraFault cameraFault(const Camera& cam);
/// "the camera target coincides with its eye", … ("" for None).
std::string describeCameraFault(CameraFault f);

}  // namespace envy
