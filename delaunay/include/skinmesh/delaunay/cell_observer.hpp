// SPDX-License-Identifier: MIT
// The one door through which a client follows the cells of a triangulation: an observer that
// Tds3 calls around every local operation (Tds3::replace and so every flip and split,
// Tds3::cone and so every cavity insertion and weight change, Tds3::raise_dimension). A client
// that keeps data per cell (marks on its triangles, priorities of its tetrahedra) holds it in
// its own arrays indexed by CellId::value -- cell ids are dense slot numbers below
// Tds3::cell_slots(), and a slot is reused only after its cell died -- and updates them here.
// FacetMarks (facet_marks.hpp) is such a client, ready to use.
#pragma once

#include <span>

namespace skinmesh::delaunay {

class Tds3;
struct CellId;

class CellObserver {
 public:
  virtual ~CellObserver() = default;
  // `dying` is about to be replaced, and is still intact: vertices and neighbours can be read,
  // and its neighbours outside it are the cells that survive around it. A facet shared by two
  // dying cells dies with them; every other facet of theirs survives, in a born cell.
  virtual void cells_dying(const Tds3& tds, std::span<const CellId> dying) = 0;
  // `born` replaced the cells reported dying just before (for the first cells of a
  // triangulation, none): linked, with the vertices they keep.
  // Their ids may be slots of cells that died, this time or earlier.
  virtual void cells_born(const Tds3& tds, std::span<const CellId> born) = 0;
  // Every cell may have been renamed or removed without a dying/born report (a raise of the
  // dimension): per-cell data must be forgotten.
  virtual void cells_renamed(const Tds3& tds) = 0;

 protected:
  CellObserver() = default;
  CellObserver(const CellObserver&) = default;
  CellObserver& operator=(const CellObserver&) = default;
};

}  // namespace skinmesh::delaunay
