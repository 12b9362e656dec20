#include <scenetree/structures/grid.hpp>

#include <cmath>
#include <string>

#include <scenetree/core/error.hpp>

namespace scenetree {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

int clamp_cells(double f) {
  return static_cast<int>(
      std::clamp(std::round(f), 1.0, static_cast<double>(kMaxGridCellsPerAxis)));
}

void check_bounds(const Rect& b, const std::string& where) {
  const bool finite = std::isfinite(b.min.x) && std::isfinite(b.min.y) && std::isfinite(b.max.x) &&
                      std::isfinite(b.max.y);
  if (!finite || b.min.x > b.max.x || b.min.y > b.max.y)
    throw InputError("", where, "a grid needs bounds with xmin <= xmax and ymin <= ymax");
}

void check_size(GridSize size, const std::string& where) {
  if (size.nx < 1 || size.ny < 1 || size.nx > kMaxGridCellsPerAxis ||
      size.ny > kMaxGridCellsPerAxis)
    throw InputError("", where,
                     "a grid has 1 to " + std::to_string(kMaxGridCellsPerAxis) +
                         " cells per axis, not " + std::to_string(size.nx) + " x " +
                         std::to_string(size.ny));
}

// A first guess of the cell holding coordinate p, from its position between
// the outer lines; the callers correct it against the lines themselves.
int guess_cell(std::span<const double> lines, int n, double p) {
  const double lo = lines[0];
  const double hi = lines[n];
  if (!(hi > lo)) return 0;
  const double f = std::floor((p - lo) / (hi - lo) * n);
  if (!(f >= 0)) return 0;  // also NaN
  return f >= n - 1 ? n - 1 : static_cast<int>(f);
}

// The cells [first, last] along one axis whose closed range meets [a, b];
// first > last when none does.
std::pair<int, int> cells_meeting(const std::vector<double>& lines, double a, double b) {
  const int n = static_cast<int>(lines.size()) - 1;
  if (b < lines[0] || a > lines[n]) return {1, 0};
  int first = guess_cell(lines, n, a);
  while (first > 0 && lines[first] >= a) --first;         // the cell below still reaches a
  while (first < n - 1 && lines[first + 1] < a) ++first;  // this one ends before a
  int last = guess_cell(lines, n, b);
  while (last < n - 1 && lines[last + 1] <= b) ++last;
  while (last > 0 && lines[last] > b) --last;
  return {first, last};
}

// The structure every grid model has: node 0 with the cells 1..nx*ny as its
// children, in order, each a leaf.
void check_model_shape(const TreeModel& model, int cells) {
  if (model.nodes.empty()) throw InputError("", "/root", "the tree has no nodes");
  const TreeNode& root = model.nodes.front();
  if (static_cast<int>(model.nodes.size()) != cells + 1 ||
      static_cast<int>(root.children.size()) != cells)
    throw InputError("", "node 0",
                     "a grid of " + std::to_string(cells) + " cells has the root and " +
                         std::to_string(cells) + " leaves; this tree has " +
                         std::to_string(model.nodes.size()) + " nodes and " +
                         std::to_string(root.children.size()) + " children of the root");
  for (int c = 0; c < cells; ++c) {
    if (root.children[c] != c + 1)
      throw InputError("", "node 0",
                       "a grid's cells are the root's children 1 to " + std::to_string(cells) +
                           " in row-major order from the bottom-left");
    if (!model.nodes[c + 1].is_leaf())
      throw InputError("", "node " + std::to_string(c + 1), "a grid cell has no children");
  }
}

}  // namespace

GridSize choose_grid_size(const Rect& bounds, int object_count, double density) {
  if (!std::isfinite(density) || !(density > 0))
    throw InputError("", "", "the grid density (cells per object) must be a positive number");
  const double most = static_cast<double>(kMaxGridCellsPerAxis) * kMaxGridCellsPerAxis;
  const double target = std::clamp(density * std::max(object_count, 0), 1.0, most);
  const double w = bounds.width();
  const double h = bounds.height();
  if (!(w > 0) && !(h > 0)) return {1, 1};
  if (!(h > 0)) return {clamp_cells(target), 1};
  if (!(w > 0)) return {1, clamp_cells(target)};
  // nx / ny = w / h and nx * ny = target; a side below one cell gets one and
  // the other side takes all the cells.
  double fx = std::sqrt(target * (w / h));
  double fy = std::sqrt(target * (h / w));
  if (fx < 1) {
    fx = 1;
    fy = target;
  } else if (fy < 1) {
    fy = 1;
    fx = target;
  }
  return {clamp_cells(fx), clamp_cells(fy)};
}

double grid_line(double lo, double hi, int n, int k) {
  if (k <= 0) return lo;
  if (k >= n) return hi;
  // Monotone in k, and never beyond hi however lo + (hi - lo) rounds.
  return std::min(hi, lo + (hi - lo) * k / n);
}

Rect grid_cell_rect(const Rect& bounds, GridSize size, int ix, int iy) {
  return {{grid_line(bounds.min.x, bounds.max.x, size.nx, ix),
           grid_line(bounds.min.y, bounds.max.y, size.ny, iy)},
          {grid_line(bounds.min.x, bounds.max.x, size.nx, ix + 1),
           grid_line(bounds.min.y, bounds.max.y, size.ny, iy + 1)}};
}

void Grid::set_size(const Rect& bounds, GridSize size) {
  bounds_ = bounds;
  nx_ = size.nx;
  ny_ = size.ny;
  xs_.resize(static_cast<std::size_t>(nx_) + 1);
  ys_.resize(static_cast<std::size_t>(ny_) + 1);
  for (int k = 0; k <= nx_; ++k) xs_[k] = grid_line(bounds.min.x, bounds.max.x, nx_, k);
  for (int k = 0; k <= ny_; ++k) ys_[k] = grid_line(bounds.min.y, bounds.max.y, ny_, k);
}

Grid Grid::build(const Scene& scene, const GridBuildOptions& options) {
  const Rect& b = scene.bounds;
  check_bounds(b, "/bounds");
  if (options.nx < 0 || options.ny < 0 || options.nx > kMaxGridCellsPerAxis ||
      options.ny > kMaxGridCellsPerAxis)
    check_size({options.nx, options.ny}, "");  // throws
  GridSize size{options.nx, options.ny};
  if (size.nx == 0 && size.ny == 0) {
    size = choose_grid_size(b, static_cast<int>(scene.objects.size()), options.density);
  } else if (size.nx == 0 || size.ny == 0) {
    // One side given: the other makes the cells as square as the bounds allow.
    const GridSize chosen =
        choose_grid_size(b, static_cast<int>(scene.objects.size()), options.density);
    const double w = b.width();
    const double h = b.height();
    if (size.nx == 0)
      size.nx = h > 0 ? clamp_cells(size.ny * w / h) : (w > 0 ? chosen.nx : 1);
    else
      size.ny = w > 0 ? clamp_cells(size.nx * h / w) : (h > 0 ? chosen.ny : 1);
  }

  Grid grid;
  grid.set_size(b, size);
  // Every (cell, object) pair, objects in order; then a counting sort by
  // cell, which keeps each cell's objects ascending.
  struct Pair {
    std::int32_t cell;
    std::int32_t object;
  };
  std::vector<Pair> pairs;
  pairs.reserve(scene.objects.size() * 2);
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const Shape& shape = scene.objects[o].shape;
    const Rect box = scenetree::bounds(shape);
    const auto [x0, x1] = cells_meeting(grid.xs_, box.min.x, box.max.x);
    const auto [y0, y1] = cells_meeting(grid.ys_, box.min.y, box.max.y);
    for (int iy = y0; iy <= y1; ++iy)
      for (int ix = x0; ix <= x1; ++ix)
        if (overlaps_cell(shape, grid.cell_rect(ix, iy)))
          pairs.push_back({iy * grid.nx_ + ix, static_cast<std::int32_t>(o)});
  }
  const std::size_t cells = static_cast<std::size_t>(grid.nx_) * grid.ny_;
  grid.offsets_.assign(cells + 1, 0);
  for (const Pair& p : pairs) ++grid.offsets_[p.cell + 1];
  for (std::size_t c = 0; c < cells; ++c) grid.offsets_[c + 1] += grid.offsets_[c];
  grid.refs_.resize(pairs.size());
  std::vector<std::int32_t> fill(grid.offsets_.begin(), grid.offsets_.end() - 1);
  for (const Pair& p : pairs) grid.refs_[fill[p.cell]++] = p.object;
  return grid;
}

Grid Grid::from_sized_model(const TreeModel& model, const Scene& scene, GridSize size,
                            const std::vector<bool>& leaf_objects_given) {
  check_size(size, "node 0");
  check_bounds(model.bounds, "/bounds");
  const int cells = size.nx * size.ny;
  check_model_shape(model, cells);
  Grid grid;
  grid.set_size(model.bounds, size);
  grid.offsets_.assign(static_cast<std::size_t>(cells) + 1, 0);
  for (int c = 0; c < cells; ++c) {
    const std::size_t node = static_cast<std::size_t>(c) + 1;
    const bool given = node < leaf_objects_given.size() ? leaf_objects_given[node] : true;
    if (given) {
      for (int o : model.nodes[node].objects) {
        if (o < 0 || o >= static_cast<int>(scene.objects.size()))
          throw InputError("", "node " + std::to_string(node),
                           "leaf refers to an object that is not in the scene");
        grid.refs_.push_back(o);
      }
    } else {
      const Rect cell = grid.cell_rect(c % size.nx, c / size.nx);
      for (std::size_t o = 0; o < scene.objects.size(); ++o)
        if (overlaps_cell(scene.objects[o].shape, cell))
          grid.refs_.push_back(static_cast<std::int32_t>(o));
    }
    grid.offsets_[node] = static_cast<std::int32_t>(grid.refs_.size());
  }
  return grid;
}

GridSize infer_grid_size(const TreeModel& model) {
  if (model.nodes.empty()) throw InputError("", "/root", "the tree has no nodes");
  const int cells = static_cast<int>(model.nodes.front().children.size());
  if (cells < 1) throw InputError("", "node 0", "a grid's root has its cells as children");
  check_model_shape(model, cells);
  const double bottom = model.nodes[1].cell.min.y;
  int nx = 1;
  while (nx < cells && model.nodes[static_cast<std::size_t>(nx) + 1].cell.min.y == bottom) ++nx;
  const GridSize size{nx, cells / nx};
  if (cells % nx != 0 || nx > kMaxGridCellsPerAxis || size.ny > kMaxGridCellsPerAxis)
    throw InputError("", "node 0", "the cells do not form a grid (row-major from the bottom-left)");
  for (int c = 0; c < cells; ++c) {
    if (model.nodes[static_cast<std::size_t>(c) + 1].cell !=
        grid_cell_rect(model.bounds, size, c % nx, c / nx))
      throw InputError("", "node " + std::to_string(c + 1),
                       "the cell is not cell (" + std::to_string(c % nx) + ", " +
                           std::to_string(c / nx) + ") of a " + std::to_string(nx) + " x " +
                           std::to_string(size.ny) + " grid over the bounds");
  }
  return size;
}

Grid Grid::from_model(const TreeModel& model, const Scene& scene,
                      const std::vector<bool>& leaf_objects_given) {
  return from_sized_model(model, scene, infer_grid_size(model), leaf_objects_given);
}

TreeModel Grid::to_model(const Scene& scene) const {
  TreeModel model;
  model.structure = StructureKind::grid;
  model.bounds = bounds_;
  const int cells = nx_ * ny_;
  model.nodes.resize(static_cast<std::size_t>(cells) + 1);
  TreeNode& root = model.nodes.front();
  root.id = 0;
  root.cell = bounds_;
  root.children.resize(cells);
  for (int c = 0; c < cells; ++c) {
    root.children[c] = c + 1;
    TreeNode& leaf = model.nodes[static_cast<std::size_t>(c) + 1];
    leaf.id = c + 1;
    leaf.cell = cell_rect(c % nx_, c / nx_);
    leaf.depth = 1;
    leaf.parent = 0;
    leaf.objects.assign(refs_.begin() + offsets_[c], refs_.begin() + offsets_[c + 1]);
  }
  assign_labels(model, scene);
  return model;
}

// ---------------------------------------------------------------------------
// The walk

GridWalk::GridWalk(const Grid& grid, const Ray& ray) {
  n_[0] = grid.nx();
  n_[1] = grid.ny();
  for (int a = 0; a < 2; ++a) {
    lines_[a] = grid.lines(a);
    origin_[a] = ray.origin[a];
    direction_[a] = ray.direction[a];
    moving_[a] = direction_[a] != 0;  // -0.0 too: parallel to this axis' lines
    step_[a] = direction_[a] > 0 ? 1 : -1;
    t_next_[a] = kInfinity;
    t_delta_[a] = moving_[a] ? (lines_[a][n_[a]] - lines_[a][0]) / n_[a] / std::abs(direction_[a])
                             : kInfinity;
  }
  steps_left_ = n_[0] + n_[1] + 2;
  if (auto in = clip_ray(ray, grid.bounds())) {
    meets_ = true;
    t0_ = in->t_enter;
    t1_ = in->t_exit;
  }
}

void GridWalk::start(GridBatch& batch) {
  if (!meets_) {
    finished_ = true;
    return;
  }
  // Per axis the cells that hold the first point P = ray.at(t0): on a moving
  // axis the one the direction points into, and the one behind it when P lies
  // on the line between them (touched at t0 only); on a parallel axis the one
  // holding the ray's line, or both when that line is a grid line.
  struct AxisCells {
    int index[2];
    bool touch[2];
    int count = 0;
  };
  AxisCells cells[2];
  for (int a = 0; a < 2; ++a) {
    const int n = n_[a];
    AxisCells& c = cells[a];
    if (moving_[a]) {
      int k = guess_cell(lines_[a], n, origin_[a] + direction_[a] * t0_);
      bool behind;
      if (step_[a] > 0) {  // the last cell whose low line the ray has reached by t0
        while (k + 1 < n && t_line(a, k + 1) <= t0_) ++k;
        while (k > 0 && t_line(a, k) > t0_) --k;
        behind = k > 0 && t_line(a, k) == t0_;
      } else {  // the first cell whose high line the ray has reached by t0
        while (k > 0 && t_line(a, k) <= t0_) --k;
        while (k + 1 < n && t_line(a, k + 1) > t0_) ++k;
        behind = k + 1 < n && t_line(a, k + 1) == t0_;
      }
      index_[a] = k;
      if (behind) {
        c.index[c.count] = k - step_[a];
        c.touch[c.count++] = true;
      }
      c.index[c.count] = k;
      c.touch[c.count++] = false;
      t_next_[a] = t_line(a, step_[a] > 0 ? k + 1 : k);
    } else {
      const double p = origin_[a];
      const std::span<const double> lines = lines_[a];
      int k = guess_cell(lines, n, p);
      while (k + 1 < n && lines[k + 1] <= p) ++k;
      while (k > 0 && lines[k] > p) --k;
      twin_[a] = k > 0 && lines[k] == p;
      if (twin_[a]) --k;
      index_[a] = k;
      for (int j = 0; j <= (twin_[a] ? 1 : 0); ++j) {
        c.index[c.count] = k + j;
        c.touch[c.count++] = false;
      }
    }
  }
  const double t_exit = std::min({t_next_[0], t_next_[1], t1_});
  // The touches first (zero length), then the cells the ray goes on in.
  for (const bool touches : {true, false}) {
    for (int i = 0; i < cells[0].count; ++i) {
      for (int j = 0; j < cells[1].count; ++j) {
        const bool touch = cells[0].touch[i] || cells[1].touch[j];
        if (touch != touches) continue;
        GridVisit& v = batch.visits[batch.count++];
        v.cell = {cells[0].index[i], cells[1].index[j]};
        v.interval = {t0_, touch ? t0_ : t_exit};
        v.entry = touch ? GridEntry::start_touch : GridEntry::start;
        v.along_line = !touch && (twin_[0] || twin_[1]);
      }
    }
  }
  if (!moving_[0] && !moving_[1]) finished_ = true;  // a zero direction: nowhere to go
}

}  // namespace scenetree
