#pragma once
// neighbor_list: finds candidate pairs and their periodic image with bins in scaled space,
// in O(N). Holds no physics.
//
// A pair (i, j), i < j, is listed when |r_ij| < R_i + R_j + skin, with
// r_ij = x_i - x_j - h n for the integer image n fixed at the build. Scaled positions are
// wrapped into [0, 1) only at a build, so n stays valid until the next one (as in LAMMPS).
#include "sim/cell.hpp"
#include "sim/types.hpp"

#include <cstdint>
#include <vector>

namespace flowarrest::sim {

// Integer image n in {-1, 0, 1}^3 packed as 9 (n0 + 1) + 3 (n1 + 1) + (n2 + 1).
constexpr int kImageCount = 27;
inline Vec3i image_of_code(int code) { return {code / 9 - 1, (code / 3) % 3 - 1, code % 3 - 1}; }

// Half list in compressed rows: pairs of i are [row_start[i], row_start[i+1]) and all have
// j > i. The transpose (col_start, col_pair) lists, for each particle, the pairs where it is j.
struct PairList {
    std::vector<std::int32_t> row_start;
    std::vector<std::int32_t> j;
    std::vector<std::uint8_t> image;
    std::vector<std::int32_t> col_start;
    std::vector<std::int32_t> col_pair;
    // Names this content: NeighborList sets it from a process-wide counter each time it writes
    // the list (build, filtering, restore); 0 for a list made elsewhere. A cache keyed by it
    // (the force loop's owned-scatter flags) is remade when it changes, and on every call at 0.
    std::uint64_t generation = 0;

    std::size_t size() const { return j.size(); }
    std::size_t particle_count() const { return row_start.empty() ? 0 : row_start.size() - 1; }
    // Index of pair (i, j) with i < j, or -1 when it is not listed.
    std::int64_t find(std::int32_t i, std::int32_t j_wanted) const;
};

// A generation no list has had before in this process (never 0).
std::uint64_t next_pair_list_generation();

// The 27 image shifts h n for the current cell, indexed by image code.
struct ImageShifts {
    Vec3 shift[kImageCount];
    explicit ImageShifts(const Mat3& h);
};

// An order of the particles that visits bins of thickness >= bin_size one after another
// (stable: ties keep their index order), so that neighbours sit close in memory. Returns
// new_to_old: position k of the new order holds old particle new_to_old[k].
std::vector<std::int32_t> spatial_order(const std::vector<Vec3>& s_wrapped, const Cell& cell,
                                        double bin_size);

// Everything a list needs to continue exactly where it was (checkpoints).
struct NeighborState {
    PairList pairs;
    std::vector<Vec3> s_at_build;
    Mat3 h_at_build = Mat3::Identity(), h_inv_at_build = Mat3::Identity();
    double r_list = 0;
};

// Two levels (docs/performance.md, "The inner list"): with an inner skin in (0, skin), the
// force loop walks an inner list, the listed pairs with |r_ij| < R_i + R_j + inner_skin,
// filtered from the full list in its order and refiltered when the particles have used up
// the inner skin; the full list is rebuilt exactly when it would be without the inner one.
// Every contact is in both lists and in the same order, so forces are the same bits.
class NeighborList {
  public:
    // skin: extra listing distance beyond contact, in d; > 0. inner_skin: in (0, skin) for two
    // levels; 0 or >= skin for one.
    explicit NeighborList(double skin = 0.2, double inner_skin = 0.0)
        : skin_(skin), inner_skin_(inner_skin) {}

    // Builds the list from scaled positions wrapped into [0, 1). Throws ConfigError when the
    // cell is narrower than twice the listing range, where the minimum image is not unique.
    void build(const std::vector<Vec3>& s_wrapped, const std::vector<double>& radius,
               const Cell& cell);

    // True when some pair may have come within contact range without being listed:
    // 2 max_i |h (s_i - s_i^0)| + ||(h - h^0)(h^0)^-1||_F r_list > skin.
    bool needs_rebuild(const std::vector<Vec3>& s, const Cell& cell) const;
    // needs_rebuild split for a caller that moves the particles itself (kick_and_drift): the
    // test "some particle moved |h (s - s_at_build)|^2 > limit_sq", or rebuild_now when the
    // cell's strain alone has used up the skin (or the particle count changed). Same decision
    // as needs_rebuild for the same s and cell h.
    struct DisplacementTest {
        bool rebuild_now = true;
        double limit_sq = 0.0;
        const std::vector<Vec3>* s_at_build = nullptr;
    };
    DisplacementTest displacement_test(std::size_t n, const Mat3& h) const;

    // The inner list: the same test against the positions and cell of its last filtering,
    // with the inner skin (rebuild_now when there is no inner list).
    DisplacementTest inner_displacement_test(std::size_t n, const Mat3& h) const;
    // Refilters the inner list from the full one at the current (unwrapped) scaled positions.
    // build() calls it; a caller calls it when inner_displacement_test says so.
    void filter_inner(const std::vector<Vec3>& s, const std::vector<double>& radius,
                      const Cell& cell);
    bool two_level() const { return inner_skin_ > 0.0 && inner_skin_ < skin_; }
    double inner_skin() const { return inner_skin_; }

    // The full list (every pair within R_i + R_j + skin at the build).
    const PairList& pairs() const { return pairs_; }
    // The list the force loop walks: the inner list when there is one, else pairs().
    const PairList& force_pairs() const { return two_level() ? inner_ : pairs_; }
    // Index in pairs() of each pair of force_pairs() (empty without an inner list).
    const std::vector<std::int32_t>& inner_to_full() const { return inner_to_full_; }
    NeighborState state() const {
        return {pairs_, s_at_build_, h_at_build_, h_inv_at_build_, r_list_};
    }
    // The full list only: a caller with an inner list calls filter_inner after restore
    // (the forces do not depend on when the inner list was filtered).
    void restore(const NeighborState& st) {
        pairs_ = st.pairs;
        pairs_.generation = next_pair_list_generation(); // a file's list has none
        s_at_build_ = st.s_at_build;
        h_at_build_ = st.h_at_build;
        h_inv_at_build_ = st.h_inv_at_build;
        r_list_ = st.r_list;
    }
    double skin() const { return skin_; }
    double listing_range() const { return r_list_; }

  private:
    double skin_;
    double inner_skin_;
    double r_list_ = 0.0; // largest listing distance, max(R_i + R_j) + skin
    PairList pairs_;
    std::vector<Vec3> s_at_build_;
    Mat3 h_at_build_ = Mat3::Identity();
    Mat3 h_inv_at_build_ = Mat3::Identity();
    // The inner list and the state of its last filtering.
    double r_inner_ = 0.0; // max(R_i + R_j) + inner_skin
    PairList inner_;
    std::vector<std::int32_t> inner_to_full_;
    std::vector<Vec3> s_at_inner_;
    Mat3 h_at_inner_ = Mat3::Identity();
    Mat3 h_inv_at_inner_ = Mat3::Identity();
    std::vector<Vec3> x_scratch_; // h s at a filtering
    // Bins in scaled space (reused between builds to avoid allocation).
    std::vector<std::int32_t> bin_of_;
    std::vector<std::int32_t> bin_start_;
    std::vector<std::int32_t> bin_members_;
};

} // namespace flowarrest::sim
