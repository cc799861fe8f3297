// Tests for core/image/ocio_display.h and the project's config/ocio/config.ocio, against the
// closed forms of the display encodings (IEC 61966-2-1 sRGB, BT.1886) and the config's own
// definitions (log2 allocation, looks).
#include "core/image/ocio_display.h"

#include <OpenColorIO/OpenColorIO.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include "core/util/error.h"
#include "temp_dir.h"

namespace envy {
namespace {

namespace OCIO = OCIO_NAMESPACE;

/// IEC 61966-2-1 sRGB encoding (the inverse EOTF), for linear values in [0, 1].
double srgbEncode(double v) { return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055; }

std::string projectConfig() { return std::string(ENVY_SOURCE_DIR) + "/config/ocio/config.ocio"; }

DisplaySettings project(const std::string& display = "", const std::string& view = "",
                        const std::string& look = "", float exposure = 0.0f) {
    DisplaySettings s;
    s.config = projectConfig();
    s.display = display, s.view = view, s.look = look, s.exposure = exposure;
    return s;
}

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

/// Restores $OCIO when a test changed it.
class OcioEnvGuard {
public:
    OcioEnvGuard() {
        if (const char* v = std::getenv("OCIO")) saved_ = v, had_ = true;
    }
    ~OcioEnvGuard() { had_ ? ::setenv("OCIO", saved_.c_str(), 1) : ::unsetenv("OCIO"); }

private:
    std::string saved_;
    bool had_ = false;
};

TEST(OcioDisplay, ProjectConfigLoadsAndValidatesInOcio21) {
    const std::string found = projectOcioConfigPath();
    ASSERT_FALSE(found.empty());
    EXPECT_EQ(std::filesystem::canonical(found), std::filesystem::canonical(projectConfig()));
    OCIO::ConstConfigRcPtr config = OCIO::Config::CreateFromFile(projectConfig().c_str());
    EXPECT_NO_THROW(config->validate());
    EXPECT_STREQ(config->getColorSpace(OCIO::ROLE_SCENE_LINEAR)->getName(), "Linear Rec.709 (sRGB)");
    EXPECT_STREQ(config->getDefaultDisplay(), "sRGB");
    EXPECT_STREQ(config->getDefaultView("sRGB"), "Standard");
}

TEST(OcioDisplay, ListsDisplaysViewsAndLooks) {
    const DisplayTransform t(project());
    EXPECT_EQ(t.display(), "sRGB");
    EXPECT_EQ(t.view(), "Standard");
    EXPECT_EQ(t.displays(), (std::vector<std::string>{"sRGB", "Display P3", "Rec.1886 Rec.709"}));
    EXPECT_EQ(t.views("sRGB"), (std::vector<std::string>{"Standard", "ACES 1.0 SDR Video", "Log", "Raw"}));
    EXPECT_EQ(t.looks(), (std::vector<std::string>{"Brighter (+1 stop)", "Darker (-1 stop)",
                                                   "Increased Contrast", "Decreased Contrast"}));
}

TEST(OcioDisplay, StandardViewIsTheSrgbCurve) {
    const DisplayTransform t(project("sRGB", "Standard"));
    // A ramp over [0, 1.25]: 8-bit output equals the rounded closed form (values above 1 clip).
    ImageRgb ramp(301, 1);
    for (int x = 0; x < ramp.width; ++x)
        ramp.at(x, 0) = Rgb(1.25f * float(x) / 300.0f, 0.5f * float(x) / 300.0f, 0.0f);
    std::vector<uint8_t> bytes;
    std::vector<float> floats;
    t.apply(ramp, bytes);
    t.apply(ramp, floats);
    ASSERT_EQ(bytes.size(), 3u * 301u);
    for (int x = 0; x < ramp.width; ++x)
        for (int c = 0; c < 3; ++c) {
            const double v = ramp.at(x, 0)[c];
            const double encoded = srgbEncode(std::min(v, 1.0));
            if (v <= 1.0) ASSERT_NEAR(floats[size_t(3 * x + c)], encoded, 2e-5) << v;
            ASSERT_EQ(bytes[size_t(3 * x + c)], uint8_t(std::lround(encoded * 255.0))) << v;
        }
    std::vector<uint8_t> px;
    ImageRgb three(3, 1);
    three.pixels = {Rgb(0.0f), Rgb(1.0f), Rgb(0.18f)};
    t.apply(three, px);
    EXPECT_EQ(px, (std::vector<uint8_t>{0, 0, 0, 255, 255, 255, 118, 118, 118}));  // 0.4614·255 = 117.7
    EXPECT_NEAR(t.apply(Rgb(0.18f)).g, 0.461356, 2e-5);
}

TEST(OcioDisplay, ExposureDoublesLinearValuesPerStop) {
    const DisplayTransform base(project()), plus1(project("", "", "", 1.0f)),
        minus2(project("", "", "", -2.0f));
    for (float v : {0.001f, 0.05f, 0.18f, 0.3f, 0.45f}) {
        EXPECT_NEAR(plus1.apply(Rgb(v)).r, base.apply(Rgb(2.0f * v)).r, 2e-5f) << v;
        EXPECT_NEAR(minus2.apply(Rgb(v)).r, base.apply(Rgb(0.25f * v)).r, 2e-5f) << v;
        EXPECT_NEAR(plus1.apply(Rgb(v)).r, srgbEncode(2.0 * v), 2e-5) << v;
    }
    EXPECT_NE(base.cacheId(), plus1.cacheId());
    EXPECT_EQ(base.cacheId(), DisplayTransform(project()).cacheId());
    EXPECT_FLOAT_EQ(plus1.exposure(), 1.0f);
}

TEST(OcioDisplay, LooksApplyBeforeTheView) {
    const DisplayTransform brighter(project("", "", "Brighter (+1 stop)")),
        darker(project("", "", "Darker (-1 stop)"));
    const DisplayTransform contrast(project("", "", "Increased Contrast"));
    for (float v : {0.01f, 0.09f, 0.18f, 0.4f}) {
        EXPECT_NEAR(brighter.apply(Rgb(v)).r, srgbEncode(2.0 * v), 2e-5) << v;
        EXPECT_NEAR(darker.apply(Rgb(v)).r, srgbEncode(0.5 * v), 2e-5) << v;
        // Contrast 1.25 about 0.18: v → 0.18·(v/0.18)^1.25.
        EXPECT_NEAR(contrast.apply(Rgb(v)).r, srgbEncode(0.18 * std::pow(v / 0.18, 1.25)), 5e-5) << v;
    }
    // Two looks, the second inverted, cancel out.
    const DisplayTransform both(project("", "", "Brighter (+1 stop), -Brighter (+1 stop)"));
    EXPECT_NEAR(both.apply(Rgb(0.3f)).r, srgbEncode(0.3), 2e-5);
}

TEST(OcioDisplay, LogRawAndAcesViews) {
    const DisplayTransform log(project("sRGB", "Log")), raw(project("sRGB", "Raw")),
        aces(project("sRGB", "ACES 1.0 SDR Video"));
    // log2 allocation over [0.18·2^-10, 0.18·2^15]: one stop is 1/25.
    EXPECT_NEAR(log.apply(Rgb(0.18f)).r, 0.4f, 1e-5f);
    EXPECT_NEAR(log.apply(Rgb(0.18f * 32.0f)).r, 0.6f, 1e-5f);
    EXPECT_NEAR(log.apply(Rgb(0.0f)).r, 0.0f, 1e-6f);
    EXPECT_EQ(raw.apply(Rgb(3.5f, -1.0f, 0.25f)), Rgb(3.5f, -1.0f, 0.25f));
    // A tone scale: monotonic (blacks crushed below ~6 stops under grey, strictly increasing
    // above), mid grey darker than the un-tone-mapped curve, highlights below 1.
    float previous = -1.0f;
    for (float stops = -8.0f; stops <= 10.0f; stops += 0.5f) {
        const float v = aces.apply(Rgb(0.18f * std::exp2(stops))).g;
        if (stops >= -5.0f)
            EXPECT_GT(v, previous) << stops;
        else
            EXPECT_GE(v, previous) << stops;
        previous = v;
    }
    const float grey = aces.apply(Rgb(0.18f)).g;
    EXPECT_GT(grey, 0.3f);
    EXPECT_LT(grey, float(srgbEncode(0.18)));
    EXPECT_LT(aces.apply(Rgb(16.0f)).g, 1.0f);
}

TEST(OcioDisplay, OtherDisplaysMatchTheirClosedForms) {
    // BT.1886 with black at 0 is a pure 2.4 power.
    const DisplayTransform rec1886(project("Rec.1886 Rec.709", "Standard"));
    for (float v : {0.01f, 0.18f, 0.5f, 1.0f})
        EXPECT_NEAR(rec1886.apply(Rgb(v)).r, std::pow(v, 1.0 / 2.4), 5e-5) << v;
    // Display P3: the published Rec.709 → P3-D65 matrix, then the sRGB curve.
    const DisplayTransform p3(project("Display P3", "Standard"));
    const Rgb red = p3.apply(Rgb(1.0f, 0.0f, 0.0f));
    EXPECT_NEAR(red.r, srgbEncode(0.8225), 2e-4);
    EXPECT_NEAR(red.g, srgbEncode(0.0332), 2e-4);
    EXPECT_NEAR(red.b, srgbEncode(0.0171), 2e-4);
    const Rgb white = p3.apply(Rgb(1.0f));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(white[c], 1.0f, 1e-4f);
}

TEST(OcioDisplay, ParallelApplyEqualsPerPixelApply) {
    const DisplayTransform t(project("sRGB", "ACES 1.0 SDR Video", "", 0.5f));
    ImageRgb img(211, 173);  // several 16k-pixel chunks, the last one partial
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            img.at(x, y) = Rgb(0.01f * float(x), 0.02f * float(y), float(x * y % 17));
    std::vector<float> out;
    t.apply(img, out);
    for (size_t i = 0; i < img.pixels.size(); i += 13) {
        const Rgb one = t.apply(img.pixels[i]);
        for (int c = 0; c < 3; ++c) ASSERT_FLOAT_EQ(out[3 * i + size_t(c)], one[c]) << i;
    }
}

TEST(OcioDisplay, GammaRaisesDisplayValuesToOneOverGammaAfterTheView) {
    DisplaySettings s = project("sRGB", "Standard");
    s.gamma = 2.0f;
    const DisplayTransform t(s);
    EXPECT_FLOAT_EQ(t.gamma(), 2.0f);
    for (double v : {0.0, 0.05, 0.18, 0.5, 1.0}) {
        const Rgb out = t.apply(Rgb(float(v), float(v), float(v)));
        EXPECT_NEAR(out.g, std::pow(srgbEncode(v), 0.5), 1e-4) << v;
    }
    // Gamma after exposure and the view: exposure +1 on 0.25 shows srgb(0.5)^(1/2).
    s.exposure = 1.0f;
    EXPECT_NEAR(DisplayTransform(s).apply(Rgb(0.25f, 0.25f, 0.25f)).r, std::pow(srgbEncode(0.5), 0.5), 1e-4);
    s.gamma = 0.0f;
    EXPECT_EQ(errorOf([&] { DisplayTransform{s}; }), projectConfig() + ": gamma must be a positive finite number");
}

TEST(OcioDisplay, ChannelViewsShowOneChannelOrTheLinearLuminanceAsGrey) {
    const Rgb c(0.3f, 0.6f, 0.05f);
    const double expected[5][3] = {{0.3, 0.6, 0.05}, {0.3, 0.3, 0.3}, {0.6, 0.6, 0.6}, {0.05, 0.05, 0.05},
                                   {0.2126 * 0.3 + 0.7152 * 0.6 + 0.0722 * 0.05, 0, 0}};
    for (int i = 0; i < 5; ++i) {
        DisplaySettings s = project("sRGB", "Standard");
        ASSERT_TRUE(parseDisplayChannels(displayChannelsNames()[size_t(i)], s.channels));
        EXPECT_EQ(int(s.channels), i);
        const Rgb out = DisplayTransform(s).apply(c);
        const double r = expected[i][0], g = i == 4 ? r : expected[i][1], b = i == 4 ? r : expected[i][2];
        EXPECT_NEAR(out.r, srgbEncode(r), 1e-4) << i;
        EXPECT_NEAR(out.g, srgbEncode(g), 1e-4) << i;
        EXPECT_NEAR(out.b, srgbEncode(b), 1e-4) << i;
    }
    DisplayChannels c2;
    EXPECT_FALSE(parseDisplayChannels("alpha", c2));
    EXPECT_STREQ(displayChannelsName(DisplayChannels::Luminance), "luminance");
}

TEST(OcioDisplay, UnknownNamesListTheValidOnes) {
    const std::string cfg = projectConfig();
    EXPECT_EQ(errorOf([&] { DisplayTransform(project("sRGB", "Filmic")); }),
              cfg +
                  ": unknown view \"Filmic\" for display \"sRGB\" (views: \"Standard\", \"ACES 1.0 SDR "
                  "Video\", \"Log\", \"Raw\")");
    EXPECT_EQ(errorOf([&] { DisplayTransform(project("XYZ")); }),
              cfg + ": unknown display \"XYZ\" (displays: \"sRGB\", \"Display P3\", \"Rec.1886 Rec.709\")");
    EXPECT_EQ(errorOf([&] { DisplayTransform(project("", "", "Punchy")); }),
              cfg +
                  ": unknown look \"Punchy\" (looks: \"Brighter (+1 stop)\", \"Darker (-1 stop)\", "
                  "\"Increased Contrast\", "
                  "\"Decreased Contrast\")");
    EXPECT_EQ(errorOf([&] { DisplayTransform(project()).views("XYZ"); }),
              cfg + ": unknown display \"XYZ\" (displays: \"sRGB\", \"Display P3\", \"Rec.1886 Rec.709\")");
}

TEST(OcioDisplay, ConfigSearchOrderIsExplicitThenOcioEnvThenProject) {
    OcioEnvGuard guard;
    test::TempDir dir;
    const std::string copy = dir.file("copy.ocio");
    std::filesystem::copy_file(projectConfig(), copy);

    ::unsetenv("OCIO");
    EXPECT_EQ(DisplayTransform().configPath(), projectOcioConfigPath());
    ::setenv("OCIO", copy.c_str(), 1);
    EXPECT_EQ(DisplayTransform().configPath(), copy);
    EXPECT_EQ(resolveOcioConfigPath(""), copy);
    DisplaySettings explicitOne;
    explicitOne.config = projectConfig();
    EXPECT_EQ(DisplayTransform(explicitOne).configPath(), projectConfig());
    ::setenv("OCIO", "", 1);  // set but empty: ignored
    EXPECT_EQ(resolveOcioConfigPath(""), projectOcioConfigPath());
}

TEST(OcioDisplay, BrokenOrMissingConfigsAreReported) {
    test::TempDir dir;
    const std::string bad = dir.file("bad.ocio");
    std::ofstream(bad) << "ocio_profile_version: 2\nroles: {scene_linear: Nowhere}\ncolorspaces: []\n";
    DisplaySettings s;
    s.config = bad;
    const std::string msg = errorOf([&] { DisplayTransform t(s); });
    EXPECT_EQ(msg.rfind(bad + ": cannot load OCIO config (", 0), 0u) << msg;
    s.config = dir.file("none.ocio");
    EXPECT_EQ(errorOf([&] { DisplayTransform t(s); }), s.config + ": cannot open OCIO config (no such file)");
}

TEST(OcioDisplay, BlenderFilmicMapsMidGreyToHalf) {
    const std::string blender = blenderOcioConfigPath();
    if (blender.empty()) GTEST_SKIP() << "Blender's OCIO config not found (run scripts/fetch-samples.sh)";
    DisplaySettings s;
    s.config = blender;
    s.view = "Filmic";
    const DisplayTransform filmic(s);
    EXPECT_EQ(filmic.display(), "sRGB");
    EXPECT_NEAR(filmic.apply(Rgb(0.18f)).g, 0.500f, 0.005f);
    s.view = "Standard";
    EXPECT_NEAR(DisplayTransform(s).apply(Rgb(0.18f)).g, srgbEncode(0.18), 1e-3);
    s.look = "Medium High Contrast";
    s.view = "Filmic";
    EXPECT_NO_THROW(DisplayTransform t(s));
}

}  // namespace
}  // namespace envy
