#include "common/errors.hpp"
#include "support/scenes.hpp"

#include "sim/neighbor_list.hpp"
#include "sim/preparation.hpp"

#include <gtest/gtest.h>

#include <set>

using namespace flowarrest::sim;

namespace {

std::set<std::pair<int, int>> listed(const PairList& pairs) {
    std::set<std::pair<int, int>> out;
    for (std::size_t i = 0; i + 1 < pairs.row_start.size(); ++i)
        for (auto p = pairs.row_start[i]; p < pairs.row_start[i + 1]; ++p)
            out.insert({static_cast<int>(i), pairs.j[static_cast<std::size_t>(p)]});
    return out;
}

std::vector<Vec3> wrapped(std::vector<Vec3> s) {
    for (auto& v : s)
        for (int k = 0; k < 3; ++k)
            v[k] -= std::floor(v[k]);
    return s;
}

} // namespace

TEST(NeighborList, ListsExactlyThePairsWithinRangeInASkewedCell) {
    auto gas = flowarrest::testing::make_gas(400, 0.3, 21, 0.0);
    Mat3 h = gas.cell.h();
    h(0, 1) = 0.45 * h(0, 0);
    h(0, 2) = -0.3 * h(0, 0);
    h(1, 2) = 0.5 * h(1, 1);
    const Cell cell(h);
    const double skin = 0.3;
    NeighborList list(skin);
    const auto s = wrapped(gas.particles.s);
    list.build(s, gas.particles.radius, cell);

    std::set<std::pair<int, int>> expected;
    for (std::size_t i = 0; i < s.size(); ++i)
        for (std::size_t j = i + 1; j < s.size(); ++j) {
            const double range = gas.particles.radius[i] + gas.particles.radius[j] + skin;
            if (cell.minimum_image(s[i], s[j]).norm() < range)
                expected.insert({static_cast<int>(i), static_cast<int>(j)});
        }
    EXPECT_EQ(listed(list.pairs()), expected);
    EXPECT_GT(expected.size(), 100u); // the scene is dense enough to test something
}

// The inner list is the subsequence of the full one within R_i + R_j + inner_skin, in its
// order, and inner_to_full names each pair's place in the full list.
TEST(NeighborList, InnerListIsTheFullListsPairsWithinTheInnerSkinInOrder) {
    auto gas = flowarrest::testing::make_gas(400, 0.3, 23, 0.0);
    Mat3 h = gas.cell.h();
    h(0, 1) = 0.3 * h(0, 0);
    const Cell cell(h);
    const double skin = 0.3, inner_skin = 0.05;
    NeighborList list(skin, inner_skin);
    ASSERT_TRUE(list.two_level());
    const auto s = wrapped(gas.particles.s);
    list.build(s, gas.particles.radius, cell);
    const PairList& full = list.pairs();
    const PairList& inner = list.force_pairs();
    const auto& to_full = list.inner_to_full();
    ASSERT_EQ(to_full.size(), inner.size());
    std::set<std::pair<int, int>> expected;
    for (std::size_t i = 0; i < s.size(); ++i)
        for (std::size_t j = i + 1; j < s.size(); ++j) {
            const double range =
                gas.particles.radius[i] + gas.particles.radius[j] + inner_skin;
            if (cell.minimum_image(s[i], s[j]).norm() < range)
                expected.insert({static_cast<int>(i), static_cast<int>(j)});
        }
    EXPECT_EQ(listed(inner), expected);
    EXPECT_GT(expected.size(), 50u);
    EXPECT_LT(inner.size(), full.size());
    for (std::size_t i = 0; i < s.size(); ++i)
        for (auto q = inner.row_start[i]; q < inner.row_start[i + 1]; ++q) {
            const auto p = static_cast<std::size_t>(to_full[static_cast<std::size_t>(q)]);
            EXPECT_GE(static_cast<std::int32_t>(p), full.row_start[i]); // same row
            EXPECT_LT(static_cast<std::int32_t>(p), full.row_start[i + 1]);
            EXPECT_EQ(full.j[p], inner.j[static_cast<std::size_t>(q)]);
            EXPECT_EQ(full.image[p], inner.image[static_cast<std::size_t>(q)]);
            if (q > inner.row_start[i]) { // increasing: the full list's order
                EXPECT_GT(p, static_cast<std::size_t>(to_full[static_cast<std::size_t>(q) - 1]));
            }
        }
    // Its displacement test uses the inner skin: a move of 0.03 (2 x 0.03 > 0.05) passes it
    // and not the full list's (0.3).
    std::vector<Vec3> moved = s;
    moved[5] += cell.to_scaled(Vec3(0.03, 0.0, 0.0));
    const auto inner_test = list.inner_displacement_test(moved.size(), cell.h());
    const auto full_test = list.displacement_test(moved.size(), cell.h());
    ASSERT_FALSE(inner_test.rebuild_now);
    ASSERT_FALSE(full_test.rebuild_now);
    const Vec3 d = cell.h() * (moved[5] - s[5]);
    EXPECT_GT(d.squaredNorm(), inner_test.limit_sq);
    EXPECT_LT(d.squaredNorm(), full_test.limit_sq);
    EXPECT_TRUE(NeighborList(skin).inner_displacement_test(moved.size(), cell.h()).rebuild_now);
}

TEST(NeighborList, ImagesReproduceTheMinimumImageVector) {
    auto gas = flowarrest::testing::make_gas(300, 0.3, 22, 0.0);
    const auto s = wrapped(gas.particles.s);
    NeighborList list(0.2);
    list.build(s, gas.particles.radius, gas.cell);
    const ImageShifts shifts(gas.cell.h());
    const auto& pairs = list.pairs();
    for (std::size_t i = 0; i < s.size(); ++i)
        for (auto p = pairs.row_start[i]; p < pairs.row_start[i + 1]; ++p) {
            const auto j = static_cast<std::size_t>(pairs.j[static_cast<std::size_t>(p)]);
            const Vec3 r = gas.cell.h() * (s[i] - s[j]) -
                           shifts.shift[pairs.image[static_cast<std::size_t>(p)]];
            EXPECT_LT((r - gas.cell.minimum_image(s[i], s[j])).norm(), 1e-12);
        }
}

TEST(NeighborList, TransposeListsEveryPairOnceUnderItsSecondParticle) {
    auto gas = flowarrest::testing::make_gas(300, 0.3, 23, 0.0);
    NeighborList list(0.2);
    list.build(wrapped(gas.particles.s), gas.particles.radius, gas.cell);
    const auto& pairs = list.pairs();
    std::vector<int> seen(pairs.size(), 0);
    for (std::size_t j = 0; j < pairs.particle_count(); ++j)
        for (auto q = pairs.col_start[j]; q < pairs.col_start[j + 1]; ++q) {
            const auto p = static_cast<std::size_t>(pairs.col_pair[static_cast<std::size_t>(q)]);
            EXPECT_EQ(pairs.j[p], static_cast<int>(j));
            ++seen[p];
        }
    for (int count : seen)
        EXPECT_EQ(count, 1);
    ASSERT_GT(pairs.size(), 0u);
    EXPECT_EQ(pairs.find(0, 0), -1);
}

TEST(NeighborList, RebuildIsRequestedByDisplacementAndByCellStrain) {
    auto gas = flowarrest::testing::make_gas(200, 0.3, 24, 0.0);
    const auto s = wrapped(gas.particles.s);
    NeighborList list(0.2);
    list.build(s, gas.particles.radius, gas.cell);
    EXPECT_FALSE(list.needs_rebuild(s, gas.cell));
    auto moved = s;
    moved[17] += gas.cell.to_scaled(Vec3(0.11, 0.0, 0.0)); // 2 x 0.11 > skin 0.2
    EXPECT_TRUE(list.needs_rebuild(moved, gas.cell));
    moved[17] = s[17] + gas.cell.to_scaled(Vec3(0.09, 0.0, 0.0));
    EXPECT_FALSE(list.needs_rebuild(moved, gas.cell));
    Mat3 h = gas.cell.h();
    h(0, 1) += 0.2 * h(1, 1); // strain 0.2 times the listing range > skin
    EXPECT_TRUE(list.needs_rebuild(s, Cell(h)));
}

TEST(NeighborList, CellNarrowerThanTwiceTheRangeIsAConfigError) {
    Particles p = make_polydisperse({8, 0.1, 1.0}, 1);
    const Cell cell = Cell::cube(2.5); // half width 1.25 < 2 R_max + skin = 1.3
    try {
        NeighborList(0.2).build(p.s, p.radius, cell);
        FAIL();
    } catch (const flowarrest::ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("cell smaller than the interaction range"),
                  std::string::npos);
    }
}

// Every write of a list (build, filtering, restore) gives it a generation no list had before
// (the force loop's cached per-thread flags are remade on a new one), and a copy keeps it.
TEST(NeighborList, EachBuildAndFilteringGivesANewGeneration) {
    auto gas = flowarrest::testing::make_gas(400, 0.3, 25, 0.0);
    const Cell cell(gas.cell.h());
    NeighborList list(0.3, 0.05);
    const auto s = wrapped(gas.particles.s);
    EXPECT_EQ(list.pairs().generation, 0u); // nothing written yet
    list.build(s, gas.particles.radius, cell);
    const std::uint64_t full = list.pairs().generation, inner = list.force_pairs().generation;
    EXPECT_NE(full, 0u);
    EXPECT_NE(inner, 0u);
    EXPECT_NE(full, inner);
    list.filter_inner(s, gas.particles.radius, cell); // the same pairs, written again
    EXPECT_EQ(list.pairs().generation, full);
    EXPECT_GT(list.force_pairs().generation, inner);
    list.build(s, gas.particles.radius, cell);
    EXPECT_GT(list.pairs().generation, full);
    EXPECT_GT(list.force_pairs().generation, list.pairs().generation); // filtered after the build
    const PairList copy = list.pairs();
    EXPECT_EQ(copy.generation, list.pairs().generation);
    EXPECT_EQ(PairList{}.generation, 0u);
    // A restored list (from a checkpoint file it has none) gets a new one.
    NeighborState saved = list.state();
    saved.pairs.generation = 0;
    NeighborList restored(0.3, 0.05);
    restored.restore(saved);
    EXPECT_NE(restored.pairs().generation, 0u);
    EXPECT_GT(restored.pairs().generation, list.force_pairs().generation);
}
