// Region-boundary bookkeeping of the base connectivity coder (see
// connectivity_shared.h).
#include "coding/connectivity_shared.h"

#include <algorithm>

#include "mesh/edge_key.h"

namespace nmc::detail {

ActiveBoundary::ActiveBoundary(std::size_t vertex_hint) {
  edges_.reserve(vertex_hint * 6);
  live_.reserve(vertex_hint * 4);
}

std::uint32_t ActiveBoundary::create(std::uint32_t from, std::uint32_t to) {
  const auto id = static_cast<std::uint32_t>(edges_.size());
  edges_.push_back({from, to, id, id, true});
  live_[directed_edge_key(from, to)] = id;
  if (out_of_.size() <= from) out_of_.resize(std::size_t{from} + 1);
  out_of_[from].push_back(id);
  return id;
}

void ActiveBoundary::kill(std::uint32_t h) {
  HalfEdge& e = edges_[h];
  e.alive = false;
  live_.erase(directed_edge_key(e.from, e.to));
  std::vector<std::uint32_t>& out = out_of_[e.from];
  out.erase(std::find(out.begin(), out.end(), h));
}

std::uint32_t ActiveBoundary::find(std::uint32_t from, std::uint32_t to) const {
  auto it = live_.find(directed_edge_key(from, to));
  return it == live_.end() ? 0xffffffffu : it->second;
}

std::uint32_t ActiveBoundary::add_seed(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  const std::uint32_t x = create(a, b), y = create(b, c), z = create(c, a);
  link(x, y);
  link(y, z);
  link(z, x);
  return x;
}

// x and y are twins (x: u->v, y: v->u), both on the boundary: the edge
// becomes interior and the loops are re-linked around it.
void ActiveBoundary::zip(std::uint32_t x, std::uint32_t y) {
  const std::uint32_t px = edges_[x].prev, nx = edges_[x].next, py = edges_[y].prev, ny = edges_[y].next;
  if (nx == y && ny == x) {
    // A loop of two: it disappears.
  } else if (nx == y) {
    link(px, ny);
  } else if (ny == x) {
    link(py, nx);
  } else {
    link(px, ny);
    link(py, nx);
  }
  kill(x);
  kill(y);
}

ActiveBoundary::Attach ActiveBoundary::attach(std::uint32_t g, std::uint32_t c, bool c_is_new) {
  const std::uint32_t a = edges_[g].from, b = edges_[g].to;
  const std::uint32_t p = edges_[g].prev, n = edges_[g].next;
  const bool c_on_boundary = !c_is_new && c < out_of_.size() && !out_of_[c].empty();
  kill(g);
  const std::uint32_t h1 = create(a, c), h2 = create(c, b);
  link(p, h1);
  link(h1, h2);
  link(h2, n);
  bool zipped = false;
  if (!c_is_new) {
    const std::uint32_t t1 = find(c, a);
    if (t1 != 0xffffffffu) {
      zip(h1, t1);
      zipped = true;
    }
    const std::uint32_t t2 = find(b, c);
    if (t2 != 0xffffffffu) {
      zip(h2, t2);
      zipped = true;
    }
  }
  return {h1, h2, c_on_boundary && !zipped};
}

void ActiveBoundary::gaps(std::uint32_t c, std::uint32_t exclude, std::vector<std::uint32_t>& out) const {
  out.clear();
  if (c >= out_of_.size()) return;
  for (std::uint32_t h : out_of_[c])
    if (h != exclude) out.push_back(h);
  std::sort(out.begin(), out.end());
}

void ActiveBoundary::glue(const Attach& at, std::uint32_t o) {
  const std::uint32_t i = edges_[o].prev;
  link(at.h1, o);
  link(i, at.h2);
}

}  // namespace nmc::detail
