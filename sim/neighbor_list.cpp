#include "sim/neighbor_list.hpp"

#include "common/errors.hpp"

#include "sim/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <sstream>

namespace flowarrest::sim {

std::int64_t PairList::find(std::int32_t i, std::int32_t j_wanted) const {
    const auto begin = static_cast<std::size_t>(row_start[static_cast<std::size_t>(i)]);
    const auto end = static_cast<std::size_t>(row_start[static_cast<std::size_t>(i) + 1]);
    for (std::size_t p = begin; p < end; ++p)
        if (j[p] == j_wanted)
            return static_cast<std::int64_t>(p);
    return -1;
}

std::uint64_t next_pair_list_generation() {
    static std::atomic<std::uint64_t> last{0};
    return last.fetch_add(1, std::memory_order_relaxed) + 1;
}

ImageShifts::ImageShifts(const Mat3& h) {
    for (int c = 0; c < kImageCount; ++c)
        shift[c] = h * image_of_code(c).cast<double>();
}

namespace {

// Transpose of a list by counting sort: for each particle, the pairs where it is j, in pair
// order.
void fill_columns(PairList& pairs, std::size_t n) {
    pairs.col_start.assign(n + 1, 0);
    for (auto jj : pairs.j)
        ++pairs.col_start[static_cast<std::size_t>(jj) + 1];
    for (std::size_t i = 0; i < n; ++i)
        pairs.col_start[i + 1] += pairs.col_start[i];
    pairs.col_pair.resize(pairs.j.size());
    std::vector<std::int32_t> fill(pairs.col_start.begin(), pairs.col_start.end() - 1);
    for (std::size_t p = 0; p < pairs.j.size(); ++p)
        pairs.col_pair[static_cast<std::size_t>(fill[static_cast<std::size_t>(pairs.j[p])]++)] =
            static_cast<std::int32_t>(p);
}

// Bins to scan along one axis around bin b: the three neighbours when there are at least
// three bins (so that they are distinct), otherwise every bin.
int axis_bins(int b, int n, int out[3]) {
    if (n >= 3) {
        out[0] = (b + n - 1) % n;
        out[1] = b;
        out[2] = (b + 1) % n;
        return 3;
    }
    for (int k = 0; k < n; ++k)
        out[k] = k;
    return n;
}

} // namespace

std::vector<std::int32_t> spatial_order(const std::vector<Vec3>& s, const Cell& cell,
                                        double bin_size) {
    const Vec3 widths = cell.perpendicular_widths();
    long nb[3];
    for (int k = 0; k < 3; ++k)
        nb[k] = std::max(1L, static_cast<long>(widths[k] / bin_size));
    std::vector<std::pair<long, std::int32_t>> keyed(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) {
        long b[3];
        for (int k = 0; k < 3; ++k)
            b[k] =
                std::clamp(static_cast<long>(s[i][k] * static_cast<double>(nb[k])), 0L, nb[k] - 1);
        keyed[i] = {(b[2] * nb[1] + b[1]) * nb[0] + b[0], static_cast<std::int32_t>(i)};
    }
    std::sort(keyed.begin(), keyed.end()); // (key, index) pairs are distinct: deterministic
    std::vector<std::int32_t> new_to_old(s.size());
    for (std::size_t k = 0; k < s.size(); ++k)
        new_to_old[k] = keyed[k].second;
    return new_to_old;
}

void NeighborList::build(const std::vector<Vec3>& s, const std::vector<double>& radius,
                         const Cell& cell) {
    const std::size_t n = s.size();
    const double max_radius = n ? *std::max_element(radius.begin(), radius.end()) : 0.0;
    r_list_ = 2.0 * max_radius + skin_;

    const Vec3 widths = cell.perpendicular_widths();
    if (!(r_list_ < 0.5 * widths.minCoeff())) {
        std::ostringstream os;
        os << "cell smaller than the interaction range: smallest perpendicular width "
           << widths.minCoeff() << " must exceed twice the listing range 2 x " << r_list_;
        throw ConfigError(os.str());
    }

    // Bin k spans 1/n_k of scaled axis k; its real thickness w_k / n_k >= r_list, so a
    // listed pair always sits in the same or adjacent bins.
    int nb[3];
    for (int k = 0; k < 3; ++k)
        nb[k] = std::max(1, static_cast<int>(widths[k] / r_list_));
    const int bin_count = nb[0] * nb[1] * nb[2];

    bin_of_.resize(n);
    bin_start_.assign(static_cast<std::size_t>(bin_count) + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
        int b[3];
        for (int k = 0; k < 3; ++k)
            b[k] = std::min(nb[k] - 1, static_cast<int>(s[i][k] * nb[k]));
        bin_of_[i] = (b[0] * nb[1] + b[1]) * nb[2] + b[2];
        ++bin_start_[static_cast<std::size_t>(bin_of_[i]) + 1];
    }
    for (int b = 0; b < bin_count; ++b)
        bin_start_[static_cast<std::size_t>(b) + 1] += bin_start_[static_cast<std::size_t>(b)];
    bin_members_.resize(n);
    {
        std::vector<std::int32_t> fill(bin_start_.begin(), bin_start_.end() - 1);
        for (std::size_t i = 0; i < n; ++i)
            bin_members_[static_cast<std::size_t>(fill[static_cast<std::size_t>(bin_of_[i])]++)] =
                static_cast<std::int32_t>(i);
    }

    const Mat3& h = cell.h();
    // Each chunk lists a contiguous range of rows; concatenating the chunks in order gives
    // the same list for any thread count.
    const int thread_count = team_threads();
    std::vector<std::vector<std::int32_t>> local_j(static_cast<std::size_t>(thread_count));
    std::vector<std::vector<std::uint8_t>> local_image(static_cast<std::size_t>(thread_count));
    pairs_.row_start.assign(n + 1, 0);

    // One chunk per team thread; alone (a busy team), one thread lists every chunk in turn.
    const auto list_chunk = [&](int t) {
        const std::size_t begin =
            n * static_cast<std::size_t>(t) / static_cast<std::size_t>(thread_count);
        const std::size_t end =
            n * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(thread_count);
        auto& my_j = local_j[static_cast<std::size_t>(t)];
        auto& my_image = local_image[static_cast<std::size_t>(t)];
        for (std::size_t i = begin; i < end; ++i) {
            const int bi = bin_of_[i];
            const int b2 = bi % nb[2], b1 = (bi / nb[2]) % nb[1], b0 = bi / (nb[1] * nb[2]);
            int c0[3], c1[3], c2[3];
            const int m0 = axis_bins(b0, nb[0], c0), m1 = axis_bins(b1, nb[1], c1),
                      m2 = axis_bins(b2, nb[2], c2);
            for (int a = 0; a < m0; ++a)
                for (int bb = 0; bb < m1; ++bb)
                    for (int c = 0; c < m2; ++c) {
                        const auto bin =
                            static_cast<std::size_t>((c0[a] * nb[1] + c1[bb]) * nb[2] + c2[c]);
                        for (auto q = bin_start_[bin]; q < bin_start_[bin + 1]; ++q) {
                            const auto jj =
                                static_cast<std::size_t>(bin_members_[static_cast<std::size_t>(q)]);
                            if (jj <= i)
                                continue;
                            Vec3 ds = s[i] - s[jj];
                            Vec3i image;
                            for (int k = 0; k < 3; ++k) {
                                const double shift = std::nearbyint(ds[k]);
                                image[k] = static_cast<int>(shift);
                                ds[k] -= shift;
                            }
                            const double range = radius[i] + radius[jj] + skin_;
                            if ((h * ds).squaredNorm() < range * range) {
                                my_j.push_back(static_cast<std::int32_t>(jj));
                                my_image.push_back(static_cast<std::uint8_t>(
                                    9 * (image[0] + 1) + 3 * (image[1] + 1) + (image[2] + 1)));
                            }
                        }
                    }
            pairs_.row_start[i + 1] = static_cast<std::int32_t>(my_j.size());
        }
    };
    run_team(static_cast<std::int64_t>(n) >= kMinParallelItems ? thread_count : 1,
             [&](int t, int threads) {
                 for (int chunk = t; chunk < thread_count; chunk += threads)
                     list_chunk(chunk);
             });
    // Row counts were stored thread-locally relative to each thread's range; make them global.
    pairs_.j.clear();
    pairs_.image.clear();
    for (int t = 0; t < thread_count; ++t) {
        const std::size_t begin =
            n * static_cast<std::size_t>(t) / static_cast<std::size_t>(thread_count);
        const std::size_t end =
            n * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(thread_count);
        const auto offset = static_cast<std::int32_t>(pairs_.j.size());
        for (std::size_t i = begin; i < end; ++i)
            pairs_.row_start[i + 1] += offset;
        pairs_.j.insert(pairs_.j.end(), local_j[static_cast<std::size_t>(t)].begin(),
                        local_j[static_cast<std::size_t>(t)].end());
        pairs_.image.insert(pairs_.image.end(), local_image[static_cast<std::size_t>(t)].begin(),
                            local_image[static_cast<std::size_t>(t)].end());
    }

    fill_columns(pairs_, n);
    pairs_.generation = next_pair_list_generation();

    s_at_build_ = s;
    h_at_build_ = h;
    h_inv_at_build_ = cell.h_inv();
    if (two_level())
        filter_inner(s, radius, cell);
}

void NeighborList::filter_inner(const std::vector<Vec3>& s, const std::vector<double>& radius,
                                const Cell& cell) {
    const std::size_t n = s.size();
    const double max_radius = n ? *std::max_element(radius.begin(), radius.end()) : 0.0;
    r_inner_ = 2.0 * max_radius + inner_skin_;
    const Mat3& h = cell.h();
    // Real positions h s and image shifts h n, as the force loop forms r_ij (a margin of
    // rounding against inner_skin, which only decides what is listed).
    x_scratch_.resize(n);
    for (std::size_t i = 0; i < n; ++i)
        x_scratch_[i] = h * s[i];
    const ImageShifts shifts(h);
    // Sequential, in the full list's order: the inner list is its subsequence. Branch-free
    // as the force loop's distance pass (every entry written, the index advanced by the
    // test): the keep-or-drop branch is unpredictable.
    const std::size_t full_size = pairs_.size();
    inner_.row_start.assign(n + 1, 0);
    inner_.j.resize(full_size);
    inner_.image.resize(full_size);
    inner_to_full_.resize(full_size);
    const std::int32_t* const full_row = pairs_.row_start.data();
    const std::int32_t* const full_j = pairs_.j.data();
    const std::uint8_t* const full_image = pairs_.image.data();
    const Vec3* const x = x_scratch_.data();
    std::int32_t* const inner_row = inner_.row_start.data();
    std::int32_t* const inner_j = inner_.j.data();
    std::uint8_t* const inner_image = inner_.image.data();
    std::int32_t* const to_full = inner_to_full_.data();
    std::size_t k = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3 x_i = x[i];
        const double r_i = radius[i] + inner_skin_;
        const auto p_end = static_cast<std::size_t>(full_row[i + 1]);
        for (auto p = static_cast<std::size_t>(full_row[i]); p < p_end; ++p) {
            const auto jj = static_cast<std::size_t>(full_j[p]);
            const double range = r_i + radius[jj];
            const bool keep =
                (x_i - x[jj] - shifts.shift[full_image[p]]).squaredNorm() < range * range;
            inner_j[k] = full_j[p];
            inner_image[k] = full_image[p];
            to_full[k] = static_cast<std::int32_t>(p);
            k += static_cast<std::size_t>(keep);
        }
        inner_row[i + 1] = static_cast<std::int32_t>(k);
    }
    inner_.j.resize(k);
    inner_.image.resize(k);
    inner_to_full_.resize(k);
    fill_columns(inner_, n);
    inner_.generation = next_pair_list_generation();
    s_at_inner_ = s;
    h_at_inner_ = h;
    h_inv_at_inner_ = cell.h_inv();
}

namespace {

// The displacement test of a list built at (s_ref, h_ref) with this skin and listing range.
NeighborList::DisplacementTest test_against(std::size_t n, const Mat3& h,
                                            const std::vector<Vec3>& s_ref, const Mat3& h_ref,
                                            const Mat3& h_inv_ref, double skin, double r_list) {
    NeighborList::DisplacementTest test;
    if (n != s_ref.size())
        return test;
    const double strain = ((h - h_ref) * h_inv_ref).norm(); // Frobenius >= 2-norm
    const double budget = skin - strain * r_list;
    if (budget <= 0.0)
        return test;
    test.rebuild_now = false;
    test.limit_sq = 0.25 * budget * budget; // 2 |d| > budget  <=>  |d|^2 > budget^2/4
    test.s_at_build = &s_ref;
    return test;
}

} // namespace

NeighborList::DisplacementTest NeighborList::displacement_test(std::size_t n,
                                                             const Mat3& h) const {
    return test_against(n, h, s_at_build_, h_at_build_, h_inv_at_build_, skin_, r_list_);
}

NeighborList::DisplacementTest NeighborList::inner_displacement_test(std::size_t n,
                                                                   const Mat3& h) const {
    if (!two_level())
        return {};
    return test_against(n, h, s_at_inner_, h_at_inner_, h_inv_at_inner_, inner_skin_, r_inner_);
}

bool NeighborList::needs_rebuild(const std::vector<Vec3>& s, const Cell& cell) const {
    const DisplacementTest test = displacement_test(s.size(), cell.h());
    if (test.rebuild_now)
        return true;
    const Mat3& h = cell.h();
    const double limit_sq = test.limit_sq;
    const auto n = static_cast<std::int64_t>(s.size());
    std::atomic<bool> exceeded{false};
    for_blocks(n, [&](std::int64_t begin, std::int64_t end) {
        bool any = false;
        for (auto k = static_cast<std::size_t>(begin); k < static_cast<std::size_t>(end); ++k)
            any |= (h * (s[k] - s_at_build_[k])).squaredNorm() > limit_sq;
        if (any)
            exceeded.store(true, std::memory_order_relaxed);
    });
    return exceeded.load(std::memory_order_relaxed);
}

} // namespace flowarrest::sim
