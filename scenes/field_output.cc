#include "scenes/field_output.h"

#include "common/files.h"
#include "common/hdf5_file.h"
#include "common/json.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <fstream>
#include <cstring>
#include <filesystem>
#include <limits>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

namespace granscale::scenes
{
  using namespace particles; // the engine, its walls, forcings and initial states
  namespace
  {
    /// The blocks that saw any window.
    template <class Bins>
    std::vector<const Bins *> weighted(const std::vector<const Bins *> &all)
    {
      std::vector<const Bins *> blocks;
      for (const auto *b : all)
        if (b->weight() > 0)
          blocks.push_back(b);
      return blocks;
    }

    /// Standard error of the weighted mean over the blocks' fields, point by point (NaN for fewer
    /// than 2): with block weights w_b (their durations), W = sum w_b and the weighted mean m,
    ///   se^2 = nb / (nb - 1) sum_b (w_b / W)^2 (x_b - m)^2,
    /// the usual block error when the blocks are equal, and right when they are not (a last short
    /// block, or a run continued from a checkpoint with a later end time, which adds its windows to
    /// blocks that already hold some).
    template <class Fields>
    std::vector<double> block_error(const std::vector<Fields> &blocks, const std::vector<double> &weights,
                                    std::vector<double> Fields::*member)
    {
      const std::size_t size = blocks.empty() ? 0 : (blocks[0].*member).size();
      std::vector<double> err(size, std::numeric_limits<double>::quiet_NaN());
      const double nb = double(blocks.size());
      double total = 0;
      for (double w : weights)
        total += w;
      if (blocks.size() > 1)
        for (std::size_t q = 0; q < size; ++q)
          {
            double m = 0;
            for (std::size_t b = 0; b < blocks.size(); ++b)
              m += weights[b] / total * (blocks[b].*member)[q];
            double s2 = 0;
            for (std::size_t b = 0; b < blocks.size(); ++b)
              {
                const double d = weights[b] / total * ((blocks[b].*member)[q] - m);
                s2 += d * d;
              }
            err[q] = std::sqrt(s2 * nb / (nb - 1));
          }
      return err;
    }

    template <class Bins>
    std::vector<double> weights_of(const std::vector<const Bins *> &blocks)
    {
      std::vector<double> w;
      for (const auto *b : blocks)
        w.push_back(b->weight());
      return w;
    }
  } // namespace

  void write_slab_fields(Hdf5File &h5, const std::vector<const coupling::SlabBins *> &all, coupling::KernelKind kind,
                         const std::vector<double> &widths)
  {
    const auto blocks = weighted(all);
    if (blocks.empty())
      return;
    coupling::SlabBins merged(blocks[0]->geometry());
    for (const auto *b : blocks)
      merged.accumulate(*b);
    const std::string root = "/coarse_grained";
    h5.write(root + "/widths", widths);
    h5.attribute(root, "kernel", std::string(coupling::kernel_names.name(kind)));
    h5.attribute(root, "bin", blocks[0]->geometry().bin);
    h5.attribute(root, "blocks", std::int64_t(blocks.size()));
    h5.attribute(root, "description",
                 "slab coarse-graining across the walled axis at each width: mean over the production windows and "
                 "standard error over blocks; docs/outputs.md");
    for (std::size_t iw = 0; iw < widths.size(); ++iw)
      {
        const double w = widths[iw];
        std::vector<coupling::SlabFields> fields;
        for (const auto *b : blocks)
          fields.push_back(coupling::smooth_slab(*b, kind, w));
        const coupling::SlabFields mean = coupling::smooth_slab(merged, kind, w);
        const std::string group = root + "/w" + std::to_string(iw);
        h5.write(group + "/y", mean.y);
        h5.attribute(group, "width", w);
        h5.attribute(group, "effective_width", mean.effective_width);
        auto field = [&](const std::string &name, const std::vector<double> &m,
                         std::vector<double> coupling::SlabFields::*member) {
          h5.write(group + "/" + name, m);
          h5.write(group + "/" + name + "_error", block_error(fields, weights_of(blocks), member));
        };
        field("density", mean.density, &coupling::SlabFields::density);
        field("temperature", mean.temperature, &coupling::SlabFields::temperature);
        field("pressure_kinetic", mean.pressure_kinetic, &coupling::SlabFields::pressure_kinetic);
        field("pressure_collisional", mean.pressure_collisional, &coupling::SlabFields::pressure_collisional);
        field("velocity", mean.velocity, &coupling::SlabFields::velocity);
        field("traction", mean.traction, &coupling::SlabFields::traction);
        field("kinetic_stress", mean.kinetic, &coupling::SlabFields::kinetic);
        field("collisional_stress", mean.collisional, &coupling::SlabFields::collisional);
        field("dissipation", mean.dissipation, &coupling::SlabFields::dissipation);
      }
  }

  namespace
  {
    /// What the XDMF of a file's grid fields describes: the box, and per width the grid's shape
    /// (slowest axis first) and its fields with their tensor rank.
    struct GridXdmf
    {
      int dim = 2;
      std::array<double, 3> lower{}, extent{};
      struct Field
      {
        std::string name;
        int rank = 0; ///< 0 scalar, 1 vector, 2 tensor
      };
      struct Width
      {
        double width = 0;
        std::vector<std::size_t> shape;
        std::vector<Field> fields;
      };
      std::vector<Width> widths;
    };

    /// `<stem>_fields.xdmf` beside `h5_path`: a spatial collection of one co-rectilinear grid per width
    /// (origin and spacing slowest axis first, as XDMF orders them), every field cell-centred and read
    /// from the HDF5 file by its relative name.
    void write_grid_xdmf(const std::string &h5_path, const GridXdmf &g)
    {
      const std::filesystem::path path(h5_path);
      const std::string file = path.filename().string();
      const std::string out = (path.parent_path() / (path.stem().string() + "_fields.xdmf")).string();
      const auto dims = [](const std::vector<std::size_t> &shape) {
        std::string s;
        for (std::size_t d : shape)
          s += (s.empty() ? "" : " ") + std::to_string(d);
        return s;
      };
      std::string x = "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n"
                      "    <Grid Name=\"grid fields\" GridType=\"Collection\" CollectionType=\"Spatial\">\n";
      for (std::size_t iw = 0; iw < g.widths.size(); ++iw)
        {
          const GridXdmf::Width &w = g.widths[iw];
          std::vector<std::size_t> nodes = w.shape;
          for (auto &n : nodes)
            ++n;
          std::string origin, spacing;
          for (int k = g.dim - 1; k >= 0; --k)
            {
              const std::size_t cells = w.shape[std::size_t(g.dim - 1 - k)];
              origin += (origin.empty() ? "" : " ") + shortest_text(g.lower[k]);
              spacing += (spacing.empty() ? "" : " ") + shortest_text(g.extent[k] / double(cells));
            }
          x += "      <Grid Name=\"w = " + shortest_text(w.width) + "\" GridType=\"Uniform\">\n";
          x += "        <Topology TopologyType=\"" + std::string(g.dim == 3 ? "3DCoRectMesh" : "2DCoRectMesh") +
               "\" Dimensions=\"" + dims(nodes) + "\"/>\n";
          x += "        <Geometry GeometryType=\"" + std::string(g.dim == 3 ? "ORIGIN_DXDYDZ" : "ORIGIN_DXDY") + "\">\n";
          x += "          <DataItem Format=\"XML\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"" +
               std::to_string(g.dim) + "\">" + origin + "</DataItem>\n";
          x += "          <DataItem Format=\"XML\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"" +
               std::to_string(g.dim) + "\">" + spacing + "</DataItem>\n        </Geometry>\n";
          for (const auto &f : w.fields)
            {
              std::vector<std::size_t> shape = w.shape;
              for (int r = 0; r < f.rank; ++r)
                shape.push_back(std::size_t(g.dim));
              const char *type = f.rank == 0 ? "Scalar" : f.rank == 1 ? "Vector" : g.dim == 3 ? "Tensor" : "Matrix";
              x += "        <Attribute Name=\"" + f.name + "\" AttributeType=\"" + type + "\" Center=\"Cell\">\n";
              x += "          <DataItem Format=\"HDF\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"" + dims(shape) +
                   "\">" + file + ":/fields/w" + std::to_string(iw) + "/" + f.name + "</DataItem>\n        </Attribute>\n";
            }
          x += "      </Grid>\n";
        }
      x += "    </Grid>\n  </Domain>\n</Xdmf>\n";
      write_file_atomically(out, x);
    }
  } // namespace

  void write_grid_fields(Hdf5File &h5, const std::vector<const coupling::GridBins *> &all,
                         const coupling::GridBins *last, coupling::KernelKind kind, const std::vector<double> &widths,
                         double box_length)
  {
    const auto blocks = weighted(all);
    if (blocks.empty())
      return;
    const int dim = blocks[0]->geometry().dim;
    coupling::GridBins total(blocks[0]->geometry());
    for (const auto *b : blocks)
      total.accumulate(*b);
    h5.write("/fields/widths", widths);
    GridXdmf grid;
    grid.dim = dim;
    {
      const coupling::GridGeometry &g = blocks[0]->geometry();
      for (int k = 0; k < dim; ++k)
        {
          grid.lower[k] = g.lower[k];
          grid.extent[k] = g.box[k];
        }
      std::vector<double> lower(g.lower.begin(), g.lower.begin() + dim), extent(g.box.begin(), g.box.begin() + dim),
        periodic(dim);
      for (int k = 0; k < dim; ++k)
        periodic[k] = g.periodic[k] ? 1.0 : 0.0;
      h5.write("/fields/lower", lower);
      h5.write("/fields/extent", extent);
      h5.write("/fields/periodic", periodic);
    }
    h5.attribute("/fields", "kernel", std::string(coupling::kernel_names.name(kind)));
    h5.attribute("/fields", "box_length", box_length);
    h5.attribute("/fields", "description",
                 "grid fields at each width: mean over the production windows, standard error over blocks of "
                 "windows, and the last window alone; cells along x fastest; docs/outputs.md");
    for (std::size_t iw = 0; iw < widths.size(); ++iw)
      {
        const double w = widths[iw];
        const std::string g = "/fields/w" + std::to_string(iw);
        const coupling::GridFields mean = coupling::smooth_grid(total, kind, w);
        const coupling::GridFields final_window = last ? coupling::smooth_grid(*last, kind, w) : coupling::GridFields();
        std::vector<coupling::GridFields> fields;
        for (const auto *b : blocks)
          fields.push_back(coupling::smooth_grid(*b, kind, w));
        std::vector<double> cells(mean.cells.begin(), mean.cells.begin() + dim);
        h5.write(g + "/cells", cells);
        h5.attribute(g, "width", w);
        // the grid's shape, slowest axis first (cells are stored with x fastest), then the components
        std::vector<std::size_t> grid_shape;
        for (int k = dim - 1; k >= 0; --k)
          grid_shape.push_back(std::size_t(mean.cells[k]));
        const auto shape = [&](int rank) {
          std::vector<std::size_t> s = grid_shape;
          for (int r = 0; r < rank; ++r)
            s.push_back(std::size_t(dim));
          return s;
        };
        grid.widths.push_back({w, grid_shape, {}});
        const auto field = [&](const std::string &name, std::vector<double> coupling::GridFields::*member, int rank) {
          h5.write(g + "/" + name, mean.*member, shape(rank));
          h5.write(g + "/" + name + "_error", block_error(fields, weights_of(blocks), member), shape(rank));
          grid.widths.back().fields.push_back({name, rank});
          grid.widths.back().fields.push_back({name + "_error", rank});
          if (last)
            {
              h5.write(g + "/last_" + name, final_window.*member, shape(rank));
              grid.widths.back().fields.push_back({"last_" + name, rank});
            }
        };
        field("density", &coupling::GridFields::density, 0);
        field("velocity", &coupling::GridFields::velocity, 1);
        field("temperature", &coupling::GridFields::temperature, 0);
        field("pressure", &coupling::GridFields::pressure, 0);
        field("kinetic_stress", &coupling::GridFields::kinetic, 2);
        field("collisional_stress", &coupling::GridFields::collisional, 2);
        if (!mean.traction.empty())
          field("traction", &coupling::GridFields::traction, 1);
      }
    write_grid_xdmf(h5.path(), grid);
  }

  void write_event_log(const std::string &path, const coupling::EventLog &log, const EventLogHeader &header)
  {
    Hdf5File h5(path);
    const auto rows = [](const std::vector<double> &v, int columns) { return v.size() / std::size_t(columns); };
    h5.write("/events/flights", log.flights, rows(log.flights, log.flight_columns()), log.flight_columns());
    h5.write("/events/collisions", log.collisions, rows(log.collisions, log.collision_columns()),
             log.collision_columns());
    h5.write("/events/wall_hits", log.wall_hits, rows(log.wall_hits, log.wall_columns()), log.wall_columns());
    h5.write("/events/windows", log.windows, rows(log.windows, 4), 4);
    h5.attribute("/events", "format", std::string("granscale event log v2 (docs/outputs.md)"));
    h5.attribute("/events", "scene", header.scene);
    h5.attribute("/events", "dimension", std::int64_t(header.dim));
    h5.attribute("/events", "height", header.height);
    h5.attribute("/events", "cross_section", header.cross_section);
    h5.attribute("/events", "diameter", header.diameter);
    h5.attribute("/events", "periodic", std::int64_t(header.periodic));
    h5.attribute("/events", "description",
                 "the production windows' flights (x0, v0, a, dt), collisions (x_i, r_ij = x_i - x_j, dp_i, energy "
                 "dissipated), wall "
                 "hits (x, wall code 2k or 2k+1, dp) and windows (end row of each kind, duration), as the engine's "
                 "observer received them");
    h5.close();
  }

  coupling::EventLog read_event_log(const std::string &path, EventLogHeader &header)
  {
    const Hdf5Reader h5(path);
    if (!h5.exists("/events/windows"))
      throw std::runtime_error(path + " is not a granscale event log (no /events/windows)");
    coupling::EventLog log;
    header.dim = int(h5.attribute("/events", "dimension"));
    header.height = h5.attribute("/events", "height");
    header.cross_section = h5.attribute("/events", "cross_section");
    header.diameter = h5.attribute("/events", "diameter");
    header.periodic = h5.attribute("/events", "periodic") != 0;
    log.dim = header.dim;
    log.flights = h5.read("/events/flights");
    log.collisions = h5.read("/events/collisions");
    log.wall_hits = h5.read("/events/wall_hits");
    log.windows = h5.read("/events/windows");
    for (const auto &[name, value] : {std::pair<const char *, double>{"height", header.height},
                                      {"cross_section", header.cross_section},
                                      {"diameter", header.diameter}})
      if (!(value > 0) || !std::isfinite(value))
        {
          char text[64];
          std::snprintf(text, sizeof text, "%g", value);
          throw std::runtime_error(path + ": attribute /events " + name + " = " + text + " is not a positive number");
        }
    // shapes, ranges, monotone windows and finite values, before anything replays it
    const double scale = std::max({header.height, header.cross_section, std::sqrt(std::abs(header.cross_section))});
    const std::string problem = coupling::check_event_log(log, scale, header.diameter, !header.periodic);
    if (!problem.empty())
      throw std::runtime_error(path + ": " + problem);
    return log;
  }
  std::string snapshot_file(const std::string &dir, int k)
  {
    char name[64];
    std::snprintf(name, sizeof name, "/snapshot_%06d.h5", k);
    return dir + name;
  }

  namespace
  {
    /// The XDMF grid of one snapshot: a polyvertex of its particles (ids as the connectivity), their
    /// positions as the geometry, velocity, id and diameter on the nodes; in a series, its time.
    std::string snapshot_grid(const std::string &h5_name, const Snapshot &s, bool with_time)
    {
      const std::size_t n = s.x.size() / std::size_t(s.dim);
      const std::string rows = std::to_string(n), d = std::to_string(s.dim);
      const auto item = [&](const std::string &dims, const char *type, const char *dataset) {
        return "      <DataItem Dimensions=\"" + dims + "\" NumberType=\"" + type +
               "\" Precision=\"8\" Format=\"HDF\">" + h5_name + ":" + dataset + "</DataItem>\n";
      };
      char time[32];
      std::snprintf(time, sizeof time, "%.17g", s.time);
      const std::string stem = h5_name.substr(0, h5_name.rfind('.'));
      return "    <Grid Name=\"" + stem + "\" GridType=\"Uniform\">\n" +
             (with_time ? "      <Time Value=\"" + std::string(time) + "\"/>\n" : std::string()) +
             "      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + rows + "\" NodesPerElement=\"1\">\n" +
             item(rows + " 1", "Int", "/ids") + "      </Topology>\n      <Geometry GeometryType=\"" +
             (s.dim == 2 ? "XY" : "XYZ") + "\">\n" + item(rows + " " + d, "Float", "/positions") +
             "      </Geometry>\n      <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n" +
             item(rows + " " + d, "Float", "/velocities") +
             "      </Attribute>\n      <Attribute Name=\"id\" AttributeType=\"Scalar\" Center=\"Node\">\n" +
             item(rows + " 1", "Int", "/ids") +
             "      </Attribute>\n      <Attribute Name=\"diameter\" AttributeType=\"Scalar\" Center=\"Node\">\n" +
             item(rows, "Float", "/diameters") + "      </Attribute>\n    </Grid>\n";
    }

    const char *xdmf_head = "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n";
    const char *xdmf_tail = "  </Domain>\n</Xdmf>\n";
    const char *series_head = "    <Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    const char *series_tail = "    </Grid>\n";

    /// The series this process has rewritten whole (its first snapshot into each directory).
    std::set<std::string> series_written;
    std::mutex series_mutex;

    /// Put `grid` before the closing tags of a series this process has written, in one write; false
    /// (and nothing written) for a series it has not, or one that does not end in the closing tags.
    bool append_to_series(const std::string &series, const std::string &grid)
    {
      std::lock_guard<std::mutex> lock(series_mutex);
      if (!series_written.count(std::filesystem::absolute(series).lexically_normal().string()))
        return false;
      const std::string tail = std::string(series_tail) + xdmf_tail;
      std::FILE *f = std::fopen(series.c_str(), "r+b");
      if (!f)
        return false;
      const bool at_end = std::fseek(f, 0, SEEK_END) == 0;
      const long size = at_end ? std::ftell(f) : -1;
      std::string end(tail.size(), '\0');
      const bool closed = size >= long(tail.size()) && std::fseek(f, size - long(tail.size()), SEEK_SET) == 0 &&
                          std::fread(&end[0], 1, end.size(), f) == end.size() && end == tail &&
                          std::fseek(f, size - long(tail.size()), SEEK_SET) == 0;
      if (!closed)
        {
          std::fclose(f);
          return false; // not the series this process wrote: write it whole
        }
      const std::string text = grid + tail;
      bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
      ok = std::fflush(f) == 0 && ok;
      ok = std::fclose(f) == 0 && ok;
      if (!ok)
        throw std::runtime_error("cannot append to " + series);
      return true;
    }
  } // namespace

  void write_snapshot(const std::string &path, const Snapshot &s)
  {
    Hdf5File h5(path);
    const std::size_t n = s.x.size() / std::size_t(s.dim);
    h5.write("/positions", s.x, n, s.dim);
    h5.write("/velocities", s.v, n, s.dim);
    std::vector<std::int64_t> ids(n);
    for (std::size_t i = 0; i < n; ++i)
      ids[i] = std::int64_t(i);
    h5.write("/ids", ids, n, 1);
    h5.write("/diameters", std::vector<double>(n, s.diameter));
    h5.write("/box", s.box);
    h5.write("/periodic", s.periodic);
    h5.attribute("/", "time", s.time);
    h5.attribute("/", "box_length", s.box[0]);
    h5.attribute("/", "diameter", s.diameter);
    h5.attribute("/", "format", std::string("granscale snapshot v3 (docs/outputs.md)"));
    h5.close();
    if (s.dim < 2)
      return; // XDMF wants two or three coordinates
    // beside it its XDMF, and the directory's series (snapshots.xdmf) with this snapshot appended
    const std::filesystem::path file(path);
    const std::string name = file.filename().string();
    const std::string grid = snapshot_grid(name, s, true);
    // a lone grid carries no time (the snapshot's time is its attribute `time`)
    write_file_atomically(std::filesystem::path(file).replace_extension(".xdmf").string(),
                          xdmf_head + snapshot_grid(name, s, false) + xdmf_tail);
    const std::string series = std::filesystem::path(file).replace_filename("snapshots.xdmf").string();
    // after this process's first snapshot into a directory (which rewrites the series, dropping a
    // restarted run's grids from this one on) the new grid goes in place of the closing tags, in one
    // write at the end: a series of k snapshots costs O(k), not O(k^2), and a process killed around
    // the write leaves the old series or the new one
    if (append_to_series(series, grid))
      return;
    std::string grids;
    {
      std::ifstream in(series);
      const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      const auto begin = text.find(series_head), end = text.rfind(series_tail);
      // the series so far, without a grid of the same name (a restarted run writes it again)
      if (begin != std::string::npos && end != std::string::npos && end > begin)
        {
          grids = text.substr(begin + std::strlen(series_head), end - begin - std::strlen(series_head));
          const std::string stem = "<Grid Name=\"" + file.stem().string() + "\"";
          const auto same = grids.find("    " + stem);
          if (same != std::string::npos)
            grids.resize(same);
        }
    }
    // the collection's grids name their files relative to the series, which lies beside them
    write_file_atomically(series, std::string(xdmf_head) + series_head + grids + grid + series_tail + xdmf_tail);
    std::lock_guard<std::mutex> lock(series_mutex);
    series_written.insert(std::filesystem::absolute(series).lexically_normal().string());
  }

  Snapshot read_snapshot(const std::string &path)
  {
    const Hdf5Reader h5(path);
    if (!h5.exists("/positions") || !h5.exists("/velocities") || !h5.exists("/box"))
      throw std::runtime_error(path + " is not a granscale snapshot (needs /positions, /velocities, /box)");
    Snapshot s;
    const auto shape = h5.shape("/positions");
    if (shape.size() != 2 || shape[1] < 1 || shape[1] > 3)
      throw std::runtime_error(path + ": /positions is not N x d");
    s.dim = int(shape[1]);
    s.x = h5.read("/positions");
    s.v = h5.read("/velocities");
    s.box = h5.read("/box");
    s.periodic = h5.read("/periodic");
    s.time = h5.attribute("/", "time");
    s.diameter = h5.attribute("/", "diameter");
    if (s.v.size() != s.x.size() || int(s.box.size()) != s.dim || int(s.periodic.size()) != s.dim)
      throw std::runtime_error(path + ": positions, velocities, box and periodic do not match");
    return s;
  }

  void write_datasets(Hdf5File &h5, const coupling::Datasets &d)
  {
    for (const auto &a : d.arrays)
      {
        if (a.rows > 0)
          h5.write(a.name, a.values, a.rows, a.cols);
        else
          h5.write(a.name, a.values);
      }
    auto split = [](const std::string &path) {
      const auto slash = path.rfind('/');
      return std::make_pair(slash == 0 ? std::string("/") : path.substr(0, slash), path.substr(slash + 1));
    };
    for (const auto &[path, value] : d.text_attributes)
      {
        const auto [object, name] = split(path);
        h5.attribute(object, name, value);
      }
    for (const auto &[path, value] : d.number_attributes)
      {
        const auto [object, name] = split(path);
        h5.attribute(object, name, value);
      }
  }
} // namespace granscale::scenes
