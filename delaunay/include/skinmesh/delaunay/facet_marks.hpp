// SPDX-License-Identifier: MIT
// A bit per triangle of a triangulation for a client, kept through the CellObserver door: a
// triangle keeps its mark for as long as it exists (an operation that keeps a facet on the
// boundary of the cells it replaces re-makes it in a born cell, and the mark follows), every
// triangle an operation makes is unmarked, and a dimension raise clears all. It also records
// what the last operation did: the triangles it destroyed (optionally only the marked ones)
// and the cells it made. The surface mesher marks its candidate triangles this way: one look
// at a cell it holds anyway instead of a hash probe per destroyed triangle.
//
// Attach with Tds3::set_observer / RegularTriangulation::set_observer before the cells to be
// marked exist; one FacetMarks follows one triangulation.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "skinmesh/base/pod_vector.hpp"
#include "skinmesh/delaunay/cell_observer.hpp"
#include "skinmesh/delaunay/tds.hpp"

namespace skinmesh::delaunay {

class FacetMarks final : public CellObserver {
 public:
  // Which destroyed triangles the last operation reports (destroyed()).
  enum class Report { kNone, kMarked, kAll };
  explicit FacetMarks(Report report = Report::kMarked) : report_(report) {}

  // Whether facet i of the live cell c is marked; mark() sets or clears it on both sides.
  bool marked(CellId c, int i) const {
    return c.value < bits_.size() && ((static_cast<unsigned>(bits_[c.value]) >> i) & 1u) != 0;
  }
  void mark(const Tds3& tds, CellId c, int i, bool on) {
    if (bits_.size() < tds.cell_slots()) cover(tds);  // cells made before any report
    set(c, i, on);
    set(tds.neighbour(c, i), tds.mirror_index(c, i), on);
  }

  // The triangles the last operation destroyed (the facets shared by two of the cells it
  // replaced), each once, as the vertices of the facet of the lower-numbered cell in
  // kFacetVertex order, in the order the cells were reported dying; with Report::kMarked
  // only the marked ones.
  struct Destroyed {
    std::array<VertexId, 3> v;
    bool marked;
  };
  const std::vector<Destroyed>& destroyed() const { return destroyed_; }
  // The cells the last operation made (for a cavity insertion: the new vertex's star).
  std::span<const CellId> born() const { return born_; }
  // Forgets what the last operation did (destroyed() and born() empty): for a caller that
  // asks after an insertion that may have changed nothing (a redundant sphere).
  void forget_last() {
    destroyed_.clear();
    born_.clear();
  }
  void set_report(Report r) { report_ = r; }

  // The same mark on both sides of every facet of the live cells (for tests).
  bool is_consistent(const Tds3& tds) const;

  void cells_dying(const Tds3& tds, std::span<const CellId> dying) override;
  void cells_born(const Tds3& tds, std::span<const CellId> born) override;
  void cells_renamed(const Tds3& tds) override;

 private:
  // bits_[c]: bit i the mark of facet i; kScratch flags the dying cells while they are
  // looked at. A dead cell's bits are clear.
  static constexpr unsigned char kScratch = 16;
  void set(CellId c, int i, bool on) {
    const auto bit = static_cast<unsigned char>(1u << i);
    bits_[c.value] = static_cast<unsigned char>(on ? bits_[c.value] | bit : bits_[c.value] & ~bit);
  }
  void cover(const Tds3& tds);

  Report report_;
  base::PodVector<unsigned char> bits_;  // per cell slot
  std::vector<Destroyed> destroyed_;
  std::vector<CellId> born_;
  std::vector<Tds3::Facet> kept_;  // marked facets of surviving cells across dying ones
};

}  // namespace skinmesh::delaunay
