// LinearMap: weighted sums of shared maps, against the same arithmetic done on the texels.
#include <gtest/gtest.h>

#include "core/util/error.h"
#include "nodes/linear_map.h"

namespace envy::nodes {
namespace {

CubeMap ramp(int n, float scale) {
    CubeMap m(n);
    for (size_t k = 0; k < m.texelCount(); ++k) m[k] = Rgb(float(k) * scale, 1.0f + float(k % 7), 0.25f * float(k % 3));
    return m;
}

void expectSame(const CubeMap& a, const CubeMap& b) {
    ASSERT_EQ(a.faceRes(), b.faceRes());
    for (size_t k = 0; k < a.texelCount(); ++k) ASSERT_EQ(a[k], b[k]) << k;
}

TEST(LinearMap, OneMapIsSharedNotCopied) {
    auto m = std::make_shared<const CubeMap>(ramp(4, 0.5f));
    auto l = LinearMap::of(m);
    EXPECT_EQ(l->mapPtr(), m);
    ASSERT_EQ(l->terms().size(), 1u);
    EXPECT_EQ(l->terms()[0].weight, Rgb(1));
    EXPECT_EQ(l->faceRes(), 4);
}

TEST(LinearMap, ScaleAndSumAreTheTexelArithmetic) {
    const CubeMap a = ramp(4, 0.5f), b = ramp(4, -0.125f);
    auto la = LinearMap::of(a), lb = LinearMap::of(b);
    const Rgb alpha(2.0f, 0.5f, 3.0f);
    auto s = LinearMap::sum(*LinearMap::scaled(*la, alpha), *lb);
    ASSERT_EQ(s->terms().size(), 2u);
    EXPECT_EQ(s->terms()[0].basis, la->terms()[0].basis);  // no new maps made
    EXPECT_EQ(s->terms()[1].basis, lb->terms()[0].basis);
    // The same float operations in the same order: bit for bit.
    expectSame(s->map(), a * alpha + b);
    // Scaling twice multiplies the weights.
    auto twice = LinearMap::scaled(*LinearMap::scaled(*la, Rgb(2)), Rgb(3));
    EXPECT_EQ(twice->terms()[0].weight, Rgb(6));
    expectSame(twice->map(), a * Rgb(6));
}

TEST(LinearMap, TermsOnOneBasisCombine) {
    auto la = LinearMap::of(ramp(2, 1.0f));
    auto s = LinearMap::sum(*LinearMap::scaled(*la, Rgb(0.25f)), *LinearMap::scaled(*la, Rgb(0.75f)));
    ASSERT_EQ(s->terms().size(), 1u);
    EXPECT_EQ(s->terms()[0].weight, Rgb(1));
    EXPECT_EQ(s->mapPtr(), la->mapPtr());  // weight 1 on one basis is the basis
}

TEST(LinearMap, LongSumsCollapseIntoOneBasis) {
    std::shared_ptr<const LinearMap> acc = LinearMap::of(ramp(2, 1.0f));
    CubeMap expected = ramp(2, 1.0f);
    for (size_t i = 1; i <= LinearMap::kMaxTerms; ++i) {
        const CubeMap m = ramp(2, float(i));
        acc = LinearMap::sum(*acc, *LinearMap::of(m));
        expected += m;
    }
    ASSERT_EQ(acc->terms().size(), 1u);
    for (size_t k = 0; k < expected.texelCount(); ++k)
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(acc->map()[k][c], expected[k][c], 1e-5f * (1 + std::abs(expected[k][c])));
}

TEST(LinearMap, RefusesToAddMapsOfDifferentResolutions) {
    try {
        LinearMap::sum(*LinearMap::of(CubeMap(2)), *LinearMap::of(CubeMap(4)));
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("2² and 4²"), std::string::npos) << e.what();
    }
}

TEST(MapBasis, RemembersRendersOnlyWhileSomeoneHoldsThem) {
    MapBasis b(std::make_shared<const CubeMap>(2));
    auto img = std::make_shared<const ImageRgb>(3, 2, Rgb(1));
    b.rememberRender(7, img);
    EXPECT_EQ(b.findRender(7), img);
    EXPECT_EQ(b.findRender(8), nullptr);
    img.reset();
    EXPECT_EQ(b.findRender(7), nullptr);
}

}  // namespace
}  // namespace envy::nodes
