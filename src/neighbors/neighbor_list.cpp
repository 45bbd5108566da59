#include "gransph/neighbors/neighbor_list.hpp"

#include <omp.h>
#include <algorithm>
#include <nanoflann.hpp>

#include "gransph/core/parallel.hpp"
#include "gransph/particles/particle_set.hpp"

namespace gransph::neighbors {
namespace {

/// nanoflann dataset adaptor over the SoA position array: no copy of the points.
struct PositionsAdaptor {
  const Vec* pts;
  std::size_t n;
  std::size_t kdtree_get_point_count() const { return n; }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return pts[i][static_cast<int>(d)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PositionsAdaptor>,
                                                 PositionsAdaptor, dim, std::uint32_t>;

/// Result set for nanoflann's findNeighbors. nanoflann's L2 metric works in squared distances, so
/// the radius handed to the tree is r^2; the exact pair criterion is applied here.
struct PairCollector {
  const particles::ParticleSet& p;
  const SearchRadius& r;
  Index i;
  double worst_sq;
  std::vector<std::int32_t>& out;
  std::vector<std::int32_t>& contact;
  void init() {}
  std::size_t size() const { return out.size(); }
  bool full() const { return true; }
  double worstDist() const { return worst_sq; }
  bool addPoint(double dist_sq, std::uint32_t j) {
    if (static_cast<Index>(j) == i) return true;
    if (p.group[j] != p.group[i]) {
      const double cut = r.contact_radius + r.skin;
      if (r.contact_radius > 0 && dist_sq < cut * cut) contact.push_back(static_cast<std::int32_t>(j));
      return true;
    }
    const double cut = r.support * 0.5 * (p.h[i] + p.h[j]) + r.skin;
    if (dist_sq < cut * cut) out.push_back(static_cast<std::int32_t>(j));
    return true;
  }
};

/// Pair ids: row i owns the pairs with j > i (a suffix of its sorted row); an entry with j < i
/// takes the id that row j gave the pair. Lists are symmetric, so the partner entry exists.
void index_pairs(NeighborList& nl) {
  const Index n = nl.n_query();
  nl.upper.resize(static_cast<std::size_t>(n));
  nl.first_pair.resize(static_cast<std::size_t>(n) + 1);
  nl.first_pair[0] = 0;
  parallel_for(n, [&](Index i) {
    const auto b = nl.index.begin() + nl.offsets[i], e = nl.index.begin() + nl.offsets[i + 1];
    nl.upper[i] = std::upper_bound(b, e, static_cast<std::int32_t>(i)) - nl.index.begin();
    nl.first_pair[i + 1] = nl.offsets[i + 1] - nl.upper[i];
  });
  for (Index i = 0; i < n; ++i) nl.first_pair[i + 1] += nl.first_pair[i];
  nl.pair.resize(nl.index.size());
  parallel_for(n, [&](Index i) {
    for (Index k = nl.offsets[i]; k < nl.offsets[i + 1]; ++k) {
      const Index j = nl.index[k];
      Index id;
      if (j > i) {
        id = nl.first_pair[i] + (k - nl.upper[i]);
      } else {
        const auto b = nl.index.begin() + nl.upper[j], e = nl.index.begin() + nl.offsets[j + 1];
        const auto it = std::lower_bound(b, e, static_cast<std::int32_t>(i));
        id = nl.first_pair[j] + (it - b);
      }
      nl.pair[k] = static_cast<std::int32_t>(id);
    }
  });
}

/// Compressed rows from per-thread buffers: thread t's buffer holds the rows of its block in
/// order, and counts[i + 1] the length of row i.
void compress(Index n, const std::vector<std::vector<std::int32_t>>& buffers, std::vector<Index>& offsets,
              std::vector<std::int32_t>& index) {
  for (Index i = 0; i < n; ++i) offsets[i + 1] += offsets[i];
  index.resize(static_cast<std::size_t>(offsets[n]));
#pragma omp parallel num_threads(static_cast <int>(buffers.size()))
  {
    const auto [b, e] = thread_block(n);
    (void)e;
    const auto& src = buffers[static_cast<std::size_t>(omp_get_thread_num())];
    std::copy(src.begin(), src.end(), index.begin() + offsets[b]);
  }
}

/// collect(i, row, contact_row) appends row i's neighbours and contact candidates.
template <class Collect>
void assemble(Index n, bool with_contact, Collect&& collect, NeighborList& nl, bool with_pairs = true) {
  nl.offsets.assign(static_cast<std::size_t>(n) + 1, 0);
  if (with_contact)
    nl.contact_offsets.assign(static_cast<std::size_t>(n) + 1, 0);
  else
    nl.contact_offsets.clear();
  const int nt = omp_get_max_threads();
  nl.build_buffers.resize(static_cast<std::size_t>(nt));
  nl.contact_buffers.resize(static_cast<std::size_t>(nt));
#pragma omp parallel num_threads(nt)
  {
    const auto [b, e] = thread_block(n);
    auto& out = nl.build_buffers[static_cast<std::size_t>(omp_get_thread_num())];
    auto& con = nl.contact_buffers[static_cast<std::size_t>(omp_get_thread_num())];
    out.clear();
    con.clear();
    for (Index i = b; i < e; ++i) {
      const std::size_t start = out.size(), cstart = con.size();
      collect(i, out, con);
      std::sort(out.begin() + static_cast<std::ptrdiff_t>(start), out.end());
      nl.offsets[static_cast<std::size_t>(i) + 1] = static_cast<Index>(out.size() - start);
      if (with_contact) {
        std::sort(con.begin() + static_cast<std::ptrdiff_t>(cstart), con.end());
        nl.contact_offsets[static_cast<std::size_t>(i) + 1] = static_cast<Index>(con.size() - cstart);
      }
    }
  }
  compress(n, nl.build_buffers, nl.offsets, nl.index);
  if (with_contact)
    compress(n, nl.contact_buffers, nl.contact_offsets, nl.contact_index);
  else
    nl.contact_index.clear();
  if (with_pairs) index_pairs(nl);
}

/// Result set for build_within: the particles j of i's group with radius[j] > 0 within
/// radius[i] + skin.
struct WithinCollector {
  const particles::ParticleSet& p;
  const std::vector<double>& radius;
  Index i;
  double worst_sq;
  std::vector<std::int32_t>& out;
  void init() {}
  std::size_t size() const { return out.size(); }
  bool full() const { return true; }
  double worstDist() const { return worst_sq; }
  bool addPoint(double dist_sq, std::uint32_t j) {
    if (static_cast<Index>(j) != i && p.group[j] == p.group[i] && radius[j] > 0 && dist_sq < worst_sq)
      out.push_back(static_cast<std::int32_t>(j));
    return true;
  }
};

}  // namespace

void build_kdtree(const particles::ParticleSet& p, const SearchRadius& r, NeighborList& out) {
  const Index n = p.n_real;
  const bool with_contact = r.contact_radius > 0;
  if (p.size() == 0)
    return assemble(
        0, with_contact, [](Index, auto&, auto&) {}, out);
  PositionsAdaptor adaptor{p.x.data(), static_cast<std::size_t>(p.size())};
  Tree tree(dim, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  const double h_max = *std::max_element(p.h.begin(), p.h.end());
  assemble(
      n, with_contact,
      [&](Index i, std::vector<std::int32_t>& list, std::vector<std::int32_t>& contact) {
        const double rad = std::max(r.support * 0.5 * (p.h[i] + h_max), r.contact_radius) + r.skin;
        PairCollector c{p, r, i, rad * rad, list, contact};
        tree.findNeighbors(c, p.x[i].data(), nanoflann::SearchParams(32, 0.0f, false));
      },
      out);
}

void build_within(const particles::ParticleSet& p, const std::vector<double>& radius, double skin, NeighborList& out) {
  const Index n = p.n_real;
  if (p.size() == 0)
    return assemble(
        0, false, [](Index, auto&, auto&) {}, out, false);
  PositionsAdaptor adaptor{p.x.data(), static_cast<std::size_t>(p.size())};
  Tree tree(dim, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  assemble(
      n, false,
      [&](Index i, std::vector<std::int32_t>& list, std::vector<std::int32_t>&) {
        if (!(radius[i] > 0)) return;
        const double rad = radius[i] + skin;
        WithinCollector c{p, radius, i, rad * rad, list};
        tree.findNeighbors(c, p.x[i].data(), nanoflann::SearchParams(32, 0.0f, false));
      },
      out, false);
}

NeighborList build_kdtree(const particles::ParticleSet& p, const SearchRadius& r) {
  NeighborList nl;
  build_kdtree(p, r, nl);
  return nl;
}

NeighborList build_brute_force(const particles::ParticleSet& p, const SearchRadius& r) {
  NeighborList nl;
  assemble(
      p.n_real, r.contact_radius > 0,
      [&](Index i, std::vector<std::int32_t>& out, std::vector<std::int32_t>& contact) {
        for (Index j = 0; j < p.size(); ++j) {
          if (j == i) continue;
          if (p.group[j] != p.group[i]) {
            const double cut = r.contact_radius + r.skin;
            if (r.contact_radius > 0 && (p.x[j] - p.x[i]).squaredNorm() < cut * cut)
              contact.push_back(static_cast<std::int32_t>(j));
            continue;
          }
          const double cut = r.support * 0.5 * (p.h[i] + p.h[j]) + r.skin;
          if ((p.x[j] - p.x[i]).squaredNorm() < cut * cut) out.push_back(static_cast<std::int32_t>(j));
        }
      },
      nl);
  return nl;
}

}  // namespace gransph::neighbors
