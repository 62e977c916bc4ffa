// SPDX-License-Identifier: MIT
// FacetMarks (facet_marks.hpp): the marks follow the facets through every local operation.
#include "skinmesh/delaunay/facet_marks.hpp"

namespace skinmesh::delaunay {

void FacetMarks::cover(const Tds3& tds) {
  while (bits_.size() < tds.cell_slots()) bits_.emplace_back();
}

// The facets of the dying cells are interior (both cells dying: the triangle dies) or on the
// boundary (the cell across survives, keeps its half of the mark, and will have a born cell
// across the same facet). Only marked facets need a look unless every destroyed triangle is
// reported; the interior ones are taken from the lower-numbered cell, in the order the cells
// come and by facet index. A dead cell's bits are cleared, so a born cell starts unmarked.
void FacetMarks::cells_dying(const Tds3& tds, std::span<const CellId> dying) {
  cover(tds);
  destroyed_.clear();
  kept_.clear();
  for (const CellId c : dying) bits_[c.value] |= kScratch;
  const bool all = report_ == Report::kAll;
  for (const CellId c : dying) {
    const unsigned m = static_cast<unsigned>(bits_[c.value]) & 15u;
    if (m == 0 && !all) continue;
    for (int i = 0; i < 4; ++i) {
      const bool on = ((m >> i) & 1u) != 0;
      if (!on && !all) continue;
      const CellId d = tds.neighbour(c, i);
      if ((bits_[d.value] & kScratch) == 0) {
        if (on) kept_.push_back({d, tds.mirror_index(c, i)});
        continue;
      }
      if (d.value < c.value || report_ == Report::kNone) continue;
      const auto& f = kFacetVertex[static_cast<std::size_t>(i)];
      destroyed_.push_back({{tds.vertex(c, f[0]), tds.vertex(c, f[1]), tds.vertex(c, f[2])}, on});
    }
  }
  for (const CellId c : dying) bits_[c.value] = 0;
}

// A kept marked facet now has a born cell across it: the mark goes on that side too.
void FacetMarks::cells_born(const Tds3& tds, std::span<const CellId> born) {
  cover(tds);
  born_.assign(born.begin(), born.end());
  for (const Tds3::Facet& f : kept_)
    set(tds.neighbour(f.cell, f.index), tds.mirror_index(f.cell, f.index), true);
  kept_.clear();
}

void FacetMarks::cells_renamed(const Tds3& tds) {
  cover(tds);
  for (unsigned char& b : bits_) b = 0;
  kept_.clear();
  forget_last();
}

bool FacetMarks::is_consistent(const Tds3& tds) const {
  for (std::uint32_t k = 0; k < tds.cell_slots(); ++k) {
    const CellId c{k};
    if (!tds.is_live(c)) continue;
    for (int i = 0; i < 4; ++i) {
      if (marked(c, i) != marked(tds.neighbour(c, i), tds.mirror_index(c, i))) return false;
    }
  }
  return true;
}

}  // namespace skinmesh::delaunay
