#include <coin/CbcModel.hpp>
#include <coin/CoinPackedMatrix.hpp>
#include <coin/CoinPackedVector.hpp>
#include <coin/OsiClpSolverInterface.hpp>

#include <stdexcept>
#include <vector>

#include "orienteering.h"

namespace mavex::lattice {

MipSolution SolveOrienteeringMip(const OrienteeringInstance& in, const OrienteeringSolution& start,
                                 const MipOptions& options) {
  const int n = in.size(), end = n - 1;
  // Columns: x_ij for arcs i -> j (i != end, j != 0, i != j), then y_k and u_k for k in 1..n-2.
  std::vector<std::pair<int, int>> arcs;
  std::vector<std::vector<int>> arc(n, std::vector<int>(n, -1));
  for (int i = 0; i < end; ++i) {
    for (int j = 1; j < n; ++j) {
      if (i == j) continue;
      arc[i][j] = static_cast<int>(arcs.size());
      arcs.emplace_back(i, j);
    }
  }
  const int inner = n - 2, first_y = static_cast<int>(arcs.size()), first_u = first_y + inner,
            columns = first_u + inner;
  const auto y = [&](int k) { return first_y + k - 1; };
  const auto u = [&](int k) { return first_u + k - 1; };
  std::vector<double> lo(columns, 0.0), hi(columns, 1.0), objective(columns, 0.0);
  for (int k = 1; k <= inner; ++k) {
    objective[y(k)] = in.weight[k];
    lo[u(k)] = 1.0;
    hi[u(k)] = inner;
  }
  CoinPackedMatrix rows(false, 0, 0);
  std::vector<double> row_lo, row_hi;
  const auto add = [&](const CoinPackedVector& row, double a, double b) {
    rows.appendRow(row);
    row_lo.push_back(a);
    row_hi.push_back(b);
  };
  {
    CoinPackedVector out0, in_end, length;
    for (int j = 1; j < n; ++j) out0.insert(arc[0][j], 1.0);
    for (int i = 0; i < end; ++i) in_end.insert(arc[i][end], 1.0);
    add(out0, 1.0, 1.0);
    add(in_end, 1.0, 1.0);
    for (std::size_t a = 0; a < arcs.size(); ++a)
      length.insert(static_cast<int>(a), in.cost[arcs[a].first][arcs[a].second]);
    add(length, -COIN_DBL_MAX, in.budget);
  }
  for (int k = 1; k <= inner; ++k) {
    CoinPackedVector into, out;
    for (int i = 0; i < end; ++i) {
      if (arc[i][k] >= 0) into.insert(arc[i][k], 1.0);
    }
    for (int j = 1; j < n; ++j) {
      if (arc[k][j] >= 0) out.insert(arc[k][j], 1.0);
    }
    into.insert(y(k), -1.0);
    out.insert(y(k), -1.0);
    add(into, 0.0, 0.0);
    add(out, 0.0, 0.0);
  }
  for (int i = 1; i <= inner; ++i) {  // MTZ: u_j >= u_i + 1 on a used arc between inner nodes
    for (int j = 1; j <= inner; ++j) {
      if (i == j) continue;
      CoinPackedVector row;
      row.insert(u(i), 1.0);
      row.insert(u(j), -1.0);
      row.insert(arc[i][j], inner);
      add(row, -COIN_DBL_MAX, inner - 1.0);
    }
  }
  OsiClpSolverInterface solver;
  solver.loadProblem(rows, lo.data(), hi.data(), objective.data(), row_lo.data(), row_hi.data());
  for (int c = 0; c < first_u; ++c) solver.setInteger(c);
  solver.setObjSense(-1.0);  // maximise
  solver.messageHandler()->setLogLevel(0);
  CbcModel model(solver);
  model.setLogLevel(0);
  model.messageHandler()->setLogLevel(0);
  model.setMaximumNodes(static_cast<int>(options.max_nodes));
  model.setMaximumSeconds(options.time_limit_s);
  model.setNumberThreads(0);
  // The warm start: the route's arcs, visits and order.
  std::vector<double> warm(columns, 0.0);
  for (int k = 1; k <= inner; ++k) warm[u(k)] = 1.0;
  for (std::size_t p = 1; p < start.route.size(); ++p) {
    const int a = start.route[p - 1], b = start.route[p];
    if (arc[a][b] < 0)
      throw std::invalid_argument("SolveOrienteeringMip: the warm start is no route from the first node to the last");
    warm[arc[a][b]] = 1.0;
    if (b != end) {
      warm[y(b)] = 1.0;
      warm[u(b)] = static_cast<double>(p);
    }
  }
  model.setBestSolution(warm.data(), columns, -start.objective, true);
  model.branchAndBound();

  MipSolution out;
  out.solution = start;
  out.nodes = model.getNodeCount();
  out.optimal = model.isProvenOptimal();
  out.bound = model.getBestPossibleObjValue();
  if (const double* best = model.bestSolution()) {
    std::vector<int> route{0};
    for (int guard = 0; route.back() != end && guard < n; ++guard) {
      int next = -1;
      for (int j = 1; j < n; ++j) {
        if (arc[route.back()][j] >= 0 && best[arc[route.back()][j]] > 0.5) next = j;
      }
      if (next < 0) break;
      route.push_back(next);
    }
    OrienteeringSolution found;
    found.route = route;
    found.cost = RouteCost(in, route);
    for (std::size_t p = 1; p + 1 < route.size(); ++p) found.objective += in.weight[route[p]];
    if (route.back() == end && found.cost <= in.budget + 1e-6 && found.objective > start.objective + 1e-9)
      out.solution = found;
  }
  out.bound = std::max(out.bound, out.solution.objective);
  return out;
}

}  // namespace mavex::lattice
