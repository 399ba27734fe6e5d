#include "por.h"

#include <algorithm>

namespace pgcd::checker {

namespace {

// The zero-time CFA edges of a location: local steps, both branches, a send's continuation, every
// receive case (a message may arrive at once). A motion only moves in a round; exit and end terminate.
template <class F>
void for_zero_time_edges(const MLoc& l, F&& f) {
  switch (l.kind) {
    case LocKind::Local:
    case LocKind::Send: f(l.next); break;
    case LocKind::Branch:
      f(l.next);
      f(l.next_false);
      break;
    case LocKind::Receive:
      for (const auto& c : l.cases) f(c.target);
      break;
    case LocKind::Motion:
    case LocKind::Exit:
    case LocKind::End: break;
  }
}

bool accepts_from(const MLoc& recv, std::size_t r) {
  return recv.sender == kAnySender || recv.sender == static_cast<int>(r);
}

bool has_case(const MLoc& recv, std::uint32_t message) {
  return std::any_of(recv.cases.begin(), recv.cases.end(),
                     [&](const MCase& c) { return c.message == message; });
}

}  // namespace

PartialOrder::PartialOrder(const Model& m) : m_(m) {
  reach_.resize(m.procs.size());
  for (std::size_t p = 0; p < m.procs.size(); ++p) {
    const auto& locs = m.procs[p].locs;
    const std::size_t n = locs.size();
    reach_[p].resize(n);
    std::vector<std::uint32_t> seen(n, 0xFFFFFFFFu);  // the start location that last visited it
    std::vector<std::uint32_t> stack;
    for (std::size_t start = 0; start < n; ++start) {
      auto& out = reach_[p][start];
      stack.assign(1, static_cast<std::uint32_t>(start));
      seen[start] = static_cast<std::uint32_t>(start);
      while (!stack.empty()) {
        const std::uint32_t u = stack.back();
        stack.pop_back();
        const MLoc& l = locs[u];
        if (l.kind == LocKind::Send && l.dest >= 0)
          out.emplace_back(static_cast<std::uint32_t>(l.dest), l.message);
        for_zero_time_edges(l, [&](std::uint32_t v) {
          if (v == kNoLoc || v >= n || seen[v] == start) return;
          seen[v] = static_cast<std::uint32_t>(start);
          stack.push_back(v);
        });
      }
      std::sort(out.begin(), out.end());
      out.erase(std::unique(out.begin(), out.end()), out.end());
    }
  }
}

bool PartialOrder::may_send_to(std::size_t r, std::uint16_t at, std::size_t q, const MLoc& recv) const {
  if (at == kTerminated || !accepts_from(recv, r)) return false;
  const auto& sends = reach_[r][at];
  auto it = std::lower_bound(sends.begin(), sends.end(), std::make_pair(static_cast<std::uint32_t>(q), 0u));
  for (; it != sends.end() && it->first == q; ++it)
    if (has_case(recv, it->second)) return true;
  return false;
}

std::size_t PartialOrder::local_process(const State& s) const {
  const std::size_t n = m_.procs.size();
  std::size_t branch = n;
  for (std::size_t p = 0; p < n; ++p) {
    if (s.loc[p] == kTerminated) continue;
    switch (m_.procs[p].locs[s.loc[p]].kind) {
      case LocKind::Local:
      case LocKind::Exit:
      case LocKind::End: return p;
      case LocKind::Branch:
        if (branch == n) branch = p;
        break;
      default: break;
    }
  }
  return branch;
}

bool PartialOrder::ample_steps(const State& s, std::vector<Successor>& out) const {
  const std::size_t n = m_.procs.size();

  // 1. A process at a local step: one successor (local, exit, end) preferred to a two-way branch.
  if (const std::size_t p = local_process(s); p != n) {
    zero_time_steps_of(m_, s, p, out);
    return true;
  }

  // 2. A waiting receiver q: all enabled sends to q, if no other process can compete for q.
  std::size_t best_q = n, best_count = n + 1;
  std::vector<char> sender(n, 0);
  for (std::size_t q = 0; q < n; ++q) {
    if (s.loc[q] == kTerminated) continue;
    const MLoc& recv = m_.procs[q].locs[s.loc[q]];
    if (recv.kind != LocKind::Receive) continue;
    std::fill(sender.begin(), sender.end(), 0);
    std::size_t count = 0;
    for (std::size_t r = 0; r < n; ++r) {
      if (r == q || s.loc[r] == kTerminated) continue;
      const MLoc& l = m_.procs[r].locs[s.loc[r]];
      if (l.kind == LocKind::Send && l.dest == static_cast<int>(q) && accepts_from(recv, r) &&
          has_case(recv, l.message)) {
        sender[r] = 1;
        ++count;
      }
    }
    if (count == 0 || count >= best_count) continue;
    bool competed = false;
    for (std::size_t r = 0; r < n && !competed; ++r)
      if (r != q && !sender[r] && may_send_to(r, s.loc[r], q, recv)) competed = true;
    if (competed) continue;
    best_q = q;
    best_count = count;
    if (count == 1) break;
  }
  if (best_q != n) {
    const MLoc& recv = m_.procs[best_q].locs[s.loc[best_q]];
    for (std::size_t r = 0; r < n; ++r) {
      if (r == best_q || s.loc[r] == kTerminated) continue;
      const MLoc& l = m_.procs[r].locs[s.loc[r]];
      if (l.kind == LocKind::Send && l.dest == static_cast<int>(best_q) && accepts_from(recv, r) &&
          has_case(recv, l.message))
        zero_time_steps_of(m_, s, r, out);
    }
    return true;
  }

  // 3. No valid candidate: every enabled zero-time step.
  zero_time_steps(m_, s, out);
  return false;
}

}  // namespace pgcd::checker
