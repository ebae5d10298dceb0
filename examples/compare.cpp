// hoil-compare: the comparison table of hoil-mujoco runs, and their learning curves as a plot.
//
//   hoil-compare runs/hopper --csv runs/hopper/comparison.csv --plot runs/hopper/curves.svg
//
// finds every summary.json under the given folders (one per run), groups the runs by task and
// algorithm, and prints one row per group: the expert's and pi_1's returns, the final return
// (mean and spread over the group's seeds), its share of the expert's, the query ratio and the
// wall time. --csv writes the same rows; --plot draws each run's eval_return_mean against
// env_steps from its metrics.csv, one colour per algorithm, with the expert and pi_1 as lines.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "cli_values.hpp"

namespace {

namespace fs = std::filesystem;

struct Run {
  fs::path folder;
  nlohmann::json summary;
  std::vector<std::pair<double, double>> curve;  // (env_steps, eval_return_mean)
};

// A field of a file read whole as a number, or an error naming the file, the place and the text.
double number_in(const fs::path& file, const std::string& where, const std::string& text) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) {
    throw std::runtime_error("'" + file.string() + "': " + where + " is '" + text + "', not a number");
  }
  return value;
}

std::vector<std::pair<double, double>> read_curve(const fs::path& csv_path) {
  std::vector<std::pair<double, double>> curve;
  std::ifstream in(csv_path);
  std::string line;
  if (!std::getline(in, line)) return curve;
  for (int row = 2; std::getline(in, line); ++row) {
    std::stringstream fields(line);
    std::string steps, seconds, mean;
    if (std::getline(fields, steps, ',') && std::getline(fields, seconds, ',') && std::getline(fields, mean, ',') &&
        !mean.empty()) {
      const std::string at = "line " + std::to_string(row);
      curve.emplace_back(number_in(csv_path, at + ", env_steps", steps), number_in(csv_path, at + ", eval_return_mean", mean));
    }
  }
  return curve;
}

// The fields the table reads of a learner run's summary.json, each of its type, or an error
// naming the file and the field.
void check_summary(const fs::path& file, const nlohmann::json& summary) {
  for (const char* field : {"task", "algo"}) {
    if (!summary.contains(field) || !summary[field].is_string()) {
      throw std::runtime_error("'" + file.string() + "': field '" + field + "' is missing or not text");
    }
  }
  for (const char* field : {"final_return_mean", "query_ratio", "wall_seconds", "expert_return_mean", "pi1_return_mean"}) {
    if (!summary.contains(field) || !summary[field].is_number()) {
      throw std::runtime_error("'" + file.string() + "': field '" + field + "' is missing or not a number");
    }
  }
}

// Each run once, however many of the given folders hold it ("runs runs/iwre-1" would otherwise
// count it as two seeds).
std::vector<Run> find_runs(const std::vector<fs::path>& roots) {
  std::vector<Run> runs;
  std::set<fs::path> seen;
  for (const fs::path& root : roots) {
    if (!fs::is_directory(root)) throw std::runtime_error("'" + root.string() + "' is not a folder");
    for (const auto& entry : fs::recursive_directory_iterator(root)) {
      if (entry.path().filename() != "summary.json") continue;
      if (!seen.insert(fs::weakly_canonical(entry.path())).second) continue;
      Run run{.folder = entry.path().parent_path(), .summary = {}, .curve = {}};
      try {
        std::ifstream(entry.path()) >> run.summary;
      } catch (const nlohmann::json::exception& e) {
        throw std::runtime_error("'" + entry.path().string() + "' is not readable JSON: " + e.what());
      }
      if (!run.summary.contains("algo")) continue;  // an expert's or pi_1's summary, not a learner run
      check_summary(entry.path(), run.summary);
      run.curve = read_curve(run.folder / "metrics.csv");
      runs.push_back(std::move(run));
    }
  }
  std::ranges::sort(runs, [](const Run& a, const Run& b) { return a.folder < b.folder; });
  return runs;
}

struct Spread {
  double mean = 0, std = 0;
};
Spread spread(const std::vector<double>& x) {
  Spread s;
  for (const double v : x) s.mean += v / double(x.size());
  for (const double v : x) s.std += (v - s.mean) * (v - s.mean) / double(x.size());
  s.std = std::sqrt(s.std);
  return s;
}

struct Row {
  std::string task, algo;
  std::size_t seeds = 0;
  double expert = 0, pi1 = 0;
  Spread final_return, query_ratio, wall;
};

std::vector<Row> rows_of(const std::vector<Run>& runs) {
  std::map<std::pair<std::string, std::string>, std::vector<const Run*>> groups;
  for (const Run& r : runs) groups[{r.summary.at("task").get<std::string>(), r.summary.at("algo").get<std::string>()}].push_back(&r);
  std::vector<Row> rows;
  for (const auto& [key, group] : groups) {
    std::vector<double> finals, ratios, walls;
    Row row;
    row.task = key.first;
    row.algo = key.second;
    row.seeds = group.size();
    for (const Run* r : group) {
      finals.push_back(r->summary.at("final_return_mean").get<double>());
      ratios.push_back(r->summary.at("query_ratio").get<double>());
      walls.push_back(r->summary.at("wall_seconds").get<double>());
      row.expert = r->summary.at("expert_return_mean").get<double>();
      row.pi1 = r->summary.at("pi1_return_mean").get<double>();
    }
    row.final_return = spread(finals);
    row.query_ratio = spread(ratios);
    row.wall = spread(walls);
    rows.push_back(row);
  }
  return rows;
}

void print_table(const std::vector<Row>& rows) {
  std::printf("%-9s %-10s %5s %9s %9s %20s %9s %11s %9s\n", "task", "algo", "seeds", "expert", "pi_1", "final return",
              "% expert", "query ratio", "wall s");
  for (const Row& r : rows) {
    char final_text[32];
    std::snprintf(final_text, sizeof final_text, "%.1f +- %.1f", r.final_return.mean, r.final_return.std);
    // A share of the expert's return means something only for positive returns (not Reacher's).
    char share[16] = "n/a";
    if (r.expert > 0) std::snprintf(share, sizeof share, "%.1f%%", 100 * r.final_return.mean / r.expert);
    std::printf("%-9s %-10s %5zu %9.1f %9.1f %20s %9s %11.4f %9.0f\n", r.task.c_str(), r.algo.c_str(), r.seeds,
                r.expert, r.pi1, final_text, share, r.query_ratio.mean, r.wall.mean);
  }
}

void write_csv(const std::vector<Row>& rows, const fs::path& path) {
  std::ofstream out(path);
  out << "task,algo,seeds,expert_return,pi1_return,final_return_mean,final_return_std,expert_fraction,query_ratio,"
         "wall_seconds\n";
  for (const Row& r : rows) {
    out << r.task << ',' << r.algo << ',' << r.seeds << ',' << r.expert << ',' << r.pi1 << ',' << r.final_return.mean
        << ',' << r.final_return.std << ',' << (r.expert > 0 ? std::to_string(r.final_return.mean / r.expert) : "") << ',' << r.query_ratio.mean << ','
        << r.wall.mean << '\n';
  }
  out.flush();
  if (!out) throw std::runtime_error("cannot write '" + path.string() + "'");
}

// One panel per task: each run's curve, coloured by algorithm; expert and pi_1 as dashed lines.
void write_plot(const std::vector<Run>& runs, const std::vector<Row>& rows, const fs::path& path) {
  static const char* colours[] = {"#d62728", "#1f77b4", "#2ca02c", "#ff7f0e", "#9467bd",
                                  "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  std::map<std::string, std::string> colour_of;
  std::vector<std::string> tasks;
  for (const Row& r : rows) {
    if (!colour_of.contains(r.algo)) colour_of[r.algo] = colours[colour_of.size() % 10];
    if (std::ranges::find(tasks, r.task) == tasks.end()) tasks.push_back(r.task);
  }
  const double width = 640, height = 360, left = 70, right = 130, top = 30, bottom = 45;
  std::ofstream svg(path);
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width << "' height='" << height * double(tasks.size())
      << "' font-family='sans-serif' font-size='12'>\n";
  for (std::size_t panel = 0; panel < tasks.size(); ++panel) {
    const std::string& task = tasks[panel];
    const double y0 = height * double(panel);
    double max_x = 1, min_y = 0, max_y = 1;
    double expert = 0, pi1 = 0;
    for (const Row& r : rows) {
      if (r.task != task) continue;
      expert = r.expert;
      pi1 = r.pi1;
      min_y = std::min({min_y, r.expert, r.pi1});
      max_y = std::max({max_y, r.expert, r.pi1});
    }
    for (const Run& run : runs) {
      if (run.summary.at("task") != task) continue;
      for (const auto& [x, y] : run.curve) {
        max_x = std::max(max_x, x);
        min_y = std::min(min_y, y);
        max_y = std::max(max_y, y);
      }
    }
    const auto px = [&](double x) { return left + (width - left - right) * x / max_x; };
    const auto py = [&](double y) { return y0 + top + (height - top - bottom) * (max_y - y) / (max_y - min_y); };
    svg << "<text x='" << left << "' y='" << y0 + 18 << "' font-weight='bold'>" << task << "</text>\n";
    svg << "<rect x='" << left << "' y='" << y0 + top << "' width='" << width - left - right << "' height='"
        << height - top - bottom << "' fill='none' stroke='#444'/>\n";
    for (int k = 0; k <= 4; ++k) {
      const double y = min_y + (max_y - min_y) * k / 4, x = max_x * k / 4;
      svg << "<text x='" << left - 6 << "' y='" << py(y) + 4 << "' text-anchor='end'>" << std::lround(y) << "</text>\n";
      svg << "<text x='" << px(x) << "' y='" << y0 + height - bottom + 16 << "' text-anchor='middle'>" << x / 1e6
          << "M</text>\n";
    }
    svg << "<text x='" << (left + width - right) / 2 << "' y='" << y0 + height - 8
        << "' text-anchor='middle'>environment steps of pi_2</text>\n";
    for (const auto& [value, name] : {std::pair{expert, "expert"}, std::pair{pi1, "pi_1"}}) {
      svg << "<line x1='" << px(0) << "' x2='" << px(max_x) << "' y1='" << py(value) << "' y2='" << py(value)
          << "' stroke='#000' stroke-dasharray='4 3'/><text x='" << px(max_x) + 4 << "' y='" << py(value) + 4 << "'>"
          << name << "</text>\n";
    }
    for (const Run& run : runs) {
      if (run.summary.at("task") != task || run.curve.empty()) continue;
      svg << "<polyline fill='none' stroke-width='1.5' stroke='" << colour_of[run.summary.at("algo").get<std::string>()]
          << "' points='";
      for (const auto& [x, y] : run.curve) svg << px(x) << ',' << py(y) << ' ';
      svg << "'/>\n";
    }
    double legend_y = y0 + top + 40;
    for (const auto& [algo, colour] : colour_of) {
      svg << "<rect x='" << width - right + 40 << "' y='" << legend_y - 9 << "' width='12' height='3' fill='" << colour
          << "'/><text x='" << width - right + 56 << "' y='" << legend_y - 4 << "'>" << algo << "</text>\n";
      legend_y += 16;
    }
  }
  svg << "</svg>\n";
  svg.flush();
  if (!svg) throw std::runtime_error("cannot write '" + path.string() + "'");
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<fs::path> roots;
  fs::path csv, plot;
  CLI::App app{"Compare hoil-mujoco runs: a table of final returns, query ratios and wall times, and learning curves."};
  app.add_option("folders", roots, "folders searched for runs (their summary.json)")->required()->check(CLI::ExistingDirectory);
  app.add_option("--csv", csv, "write the table as CSV here");
  app.add_option("--plot", plot, "write the learning curves as SVG here");
  hoil::examples::check_values(app);
  CLI11_PARSE(app, argc, argv);
  try {
    // An output inside a run folder would replace its summary.json or metrics.csv (or sit among
    // its results): refused before anything is written.
    for (const fs::path& output : {csv, plot}) {
      if (!output.empty() && fs::exists(fs::absolute(output).parent_path() / "summary.json")) {
        throw std::runtime_error("'" + output.string() + "' is in a run's folder (beside its summary.json); write it elsewhere");
      }
    }
    if (!csv.empty() && !plot.empty() && fs::weakly_canonical(csv) == fs::weakly_canonical(plot)) {
      throw std::runtime_error("--csv and --plot are the same file '" + csv.string() + "'");
    }
    const std::vector<Run> runs = find_runs(roots);
    if (runs.empty()) throw std::runtime_error("no hoil-mujoco run (summary.json with an 'algo') under the given folders");
    const std::vector<Row> rows = rows_of(runs);
    print_table(rows);
    if (!csv.empty()) write_csv(rows, csv);
    if (!plot.empty()) write_plot(runs, rows, plot);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hoil-compare: %s\n", e.what());
    return 2;
  }
}
