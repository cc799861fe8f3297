#pragma once
/// \file Scenes, maps and scratch folders shared by the transport tests.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>
#include <string>

#include "core/envmap/cubemap.h"
#include "core/scene/primitives.h"
#include "core/scene/scene.h"

namespace envy::test {

/// A scratch folder removed at the end of the test.
class TempDir {
public:
    TempDir() {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        path_ =
            std::filesystem::temp_directory_path() /
            (std::string("envy-transport-") + (info ? info->name() : "x") + "-" + std::to_string(::getpid()));
        std::filesystem::remove_all(path_);
        std::filesystem::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    std::string str() const { return path_.string(); }
    const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
};

inline Material diffuse(Rgb kd) {
    Material m;
    m.kd = kd;
    m.ks = Rgb(0);
    m.exponent = 1;
    return m;
}

inline Material phong(Rgb kd, Rgb ks, float exponent) {
    Material m;
    m.kd = kd;
    m.ks = ks;
    m.exponent = exponent;
    return m;
}

/// A unit sphere at the origin seen from +Z (camera at (0, 0, 4), 40° field of view, so the
/// background shows around it), optionally above a ground plane at y = −1.
inline Scene sphereScene(int pixels, int faceRes, int spp, const Material& sphere, bool ground = false,
                         const Material& groundMaterial = diffuse(Rgb(0.5f))) {
    Scene s;
    s.camera.eye = Vec3(0, 0, 4);
    s.camera.target = Vec3(0, 0, 0);
    s.camera.up = Vec3(0, 1, 0);
    s.camera.fovYDeg = 40;
    s.camera.width = s.camera.height = pixels;
    s.transport.lightFaceRes = faceRes;
    s.transport.samplesPerPixel = spp;
    addShape(s, "sphere", makeSphere(1.0f, 48), glm::mat4(1.0f), sphere);
    if (ground) {
        addShape(s, "ground", makePlane(40.0f), glm::translate(glm::mat4(1.0f), Vec3(0, -1, 0)),
                 groundMaterial);
        // Look down a little so the ground and the sphere's shadow are in view.
        s.camera.eye = Vec3(0, 1.6f, 4.2f);
        s.camera.target = Vec3(0, -0.4f, 0);
    }
    return s;
}

/// A smooth synthetic sky: blue-white zenith gradient, brown ground, a soft warm "sun"
/// lobe, all strictly positive.
inline CubeMap syntheticSky(int faceRes) {
    CubeMap m(faceRes);
    const Vec3 sun = glm::normalize(Vec3(0.5f, 0.6f, 0.35f));
    for (size_t k = 0; k < m.texelCount(); ++k) {
        const Vec3 d = m.direction(k);
        const float up = std::max(d.y, 0.0f);
        Rgb c = d.y >= 0 ? glm::mix(Rgb(0.9f, 0.95f, 1.0f), Rgb(0.25f, 0.45f, 0.9f), up)
                         : Rgb(0.3f, 0.22f, 0.15f);
        const float s = std::max(glm::dot(d, sun), 0.0f);
        c += Rgb(6.0f, 5.0f, 3.5f) * std::pow(s, 24.0f);
        m[k] = c;
    }
    return m;
}

}  // namespace envy::test
