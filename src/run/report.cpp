// The best-design report (see report.hpp). The content is built once as a list of blocks
// (headings, paragraphs, tables, pictures) and rendered twice, as Markdown and as HTML.
// Numbers are shown to 4 significant digits with their units (display()); the logs hold them
// exactly. The report leads with the answer: the design, feasible or not, its objectives
// against the base design and which constraints bind.
#include "flapir/run/report.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "flapir/physics/flapping_mav.hpp"
#include "flapir/io/atomic_file.hpp"
#include "flapir/io/input_error.hpp"
#include "flapir/run/optimization_run.hpp"
#include "flapir/io/results_writer.hpp"
#include "flapir/io/number_text.hpp"

namespace flapir::run {

using io::InputError;
using io::RunConfig;
using io::crossover_name;
using io::history_csv;
using io::read_file;
using io::strategy_name;
using io::write_file_atomically;

namespace fs = std::filesystem;
using io::detail::number_text;

namespace {

// A number for people: 4 significant digits ("nan" when undefined), with its unit if any.
std::string display(double v, const std::string& unit = "") {
  if (std::isnan(v)) return "nan";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return unit.empty() ? std::string(buf) : std::string(buf) + " " + unit;
}

// The unit of an output or design field, from its name ("" when dimensionless).
std::string unit_of(const std::string& name) {
  const auto ends = [&](const char* tail) {
    const std::string t(tail);
    return name.size() >= t.size() && name.compare(name.size() - t.size(), t.size(), t) == 0;
  };
  if (ends("_Nm")) return "N m";
  if (ends("_N")) return "N";
  if (ends("_W")) return "W";
  if (ends("_hz")) return "Hz";
  if (ends("_deg")) return "deg";
  if (ends("_s")) return "s";
  if (ends(".span") || ends("_chord") || ends("root_x") || ends("root_y") || ends("root_z")) return "m";
  if (ends("speed")) return "m/s";
  if (ends("density")) return "kg/m^3";
  return "";
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Block {
  enum Kind { kHeading, kParagraph, kTable, kPicture } kind;
  std::string text;                           // heading / paragraph / picture caption
  std::vector<std::vector<std::string>> rows; // table, first row the header
  std::string file;                           // picture file name in the report directory
  int level = 2;
  bool align_numbers = true;                  // table: numbers right-aligned (HTML)
};

class Document {
 public:
  void heading(const std::string& t, int level = 2) { blocks_.push_back({Block::kHeading, t, {}, "", level}); }
  void paragraph(const std::string& t) { blocks_.push_back({Block::kParagraph, t, {}, "", 0}); }
  // A table, first row the header. `align_numbers`: right-align numeric cells (columns of
  // numbers); false for item/value lists.
  void table(std::vector<std::vector<std::string>> rows, bool align_numbers = true) {
    blocks_.push_back({Block::kTable, "", std::move(rows), "", 0, align_numbers});
  }
  void picture(const std::string& file, const std::string& caption) {
    blocks_.push_back({Block::kPicture, caption, {}, file, 0});
  }

  std::string markdown(const fs::path& dir) const {
    std::ostringstream os;
    for (const Block& b : blocks_) {
      switch (b.kind) {
        case Block::kHeading: os << std::string(b.level, '#') << ' ' << b.text << "\n\n"; break;
        case Block::kParagraph: os << b.text << "\n\n"; break;
        case Block::kTable:
          for (std::size_t r = 0; r < b.rows.size(); ++r) {
            os << '|';
            for (const std::string& c : b.rows[r]) os << ' ' << c << " |";
            os << '\n';
            if (r == 0) {
              os << '|';
              for (std::size_t c = 0; c < b.rows[0].size(); ++c) os << "---|";
              os << '\n';
            }
          }
          os << '\n';
          break;
        case Block::kPicture:
          if (fs::exists(dir / b.file))
            os << "![" << b.text << "](" << b.file << ")\n\n*" << b.text << "*\n\n";
          else
            os << "> **Picture not drawn:** " << b.text << " (" << missing_note_ << ")\n\n";
          break;
      }
    }
    return os.str();
  }

  std::string html(const fs::path& dir, const std::string& title) const {
    std::ostringstream os;
    os << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>"
       << escape(title) << "</title>\n<style>\n"
       << "body{font-family:system-ui,-apple-system,'Segoe UI',Roboto,Arial,sans-serif;"
          "max-width:1000px;margin:2em auto;padding:0 1em;color:#1b1b1b;line-height:1.45}\n"
       << "h1{font-size:1.7em;border-bottom:2px solid #2b5d8a;padding-bottom:.2em}"
          "h2{font-size:1.3em;margin-top:1.8em;color:#2b5d8a}\n"
       << "table{border-collapse:collapse;margin:.6em 0 1.2em;font-size:.92em}"
          "th,td{border:1px solid #c8ced6;padding:.3em .7em;text-align:left}"
          "th{background:#eef2f6}td.num{text-align:right;font-variant-numeric:tabular-nums}\n"
       << "tr:nth-child(even) td{background:#f8fafc}"
          "figure{margin:1em 0}img{max-width:100%;border:1px solid #dde}"
          "figcaption{font-size:.9em;color:#555}\n"
       << ".note{background:#fff4e5;border-left:4px solid #e69500;padding:.6em 1em}\n"
       << "</style></head><body>\n";
    for (const Block& b : blocks_) {
      switch (b.kind) {
        case Block::kHeading:
          os << "<h" << b.level << ">" << escape(b.text) << "</h" << b.level << ">\n";
          break;
        case Block::kParagraph: os << "<p>" << inline_html(b.text) << "</p>\n"; break;
        case Block::kTable:
          os << "<table>\n";
          for (std::size_t r = 0; r < b.rows.size(); ++r) {
            os << "<tr>";
            for (const std::string& c : b.rows[r]) {
              const bool numeric = r > 0 && b.align_numbers && looks_numeric(c);
              os << (r == 0 ? "<th>" : numeric ? "<td class=\"num\">" : "<td>") << inline_html(c)
                 << (r == 0 ? "</th>" : "</td>");
            }
            os << "</tr>\n";
          }
          os << "</table>\n";
          break;
        case Block::kPicture:
          if (fs::exists(dir / b.file)) {
            os << "<figure><img alt=\"" << escape(b.text) << "\" src=\"data:image/png;base64,"
               << base64(read_file((dir / b.file).string()).value_or("")) << "\"><figcaption>" << escape(b.text)
               << "</figcaption></figure>\n";
          } else {
            os << "<p class=\"note\"><b>Picture not drawn:</b> " << escape(b.text) << " ("
               << escape(missing_note_) << ")</p>\n";
          }
          break;
      }
    }
    os << "</body></html>\n";
    return os.str();
  }

  void set_missing_note(const std::string& note) { missing_note_ = note; }

 private:
  static std::string escape(const std::string& s) {
    std::string out;
    for (char c : s) {
      switch (c) {
        case '&': out += "&amp;"; break;
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        case '"': out += "&quot;"; break;
        default: out += c;
      }
    }
    return out;
  }
  // `code` spans and **bold** of the Markdown text, as HTML.
  static std::string inline_html(const std::string& s) {
    std::string e = escape(s), out;
    bool code = false, bold = false;
    for (std::size_t i = 0; i < e.size(); ++i) {
      if (e[i] == '`') {
        out += code ? "</code>" : "<code>";
        code = !code;
      } else if (!code && e.compare(i, 2, "**") == 0) {
        out += bold ? "</b>" : "<b>";
        bold = !bold;
        ++i;
      } else {
        out += e[i];
      }
    }
    return out;
  }
  static bool looks_numeric(const std::string& s) {
    if (s.empty()) return false;
    char* end = nullptr;
    std::strtod(s.c_str(), &end);
    return end && *end == '\0';
  }
  static std::string base64(const std::string& data) {
    static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    std::size_t i = 0;
    for (; i + 2 < data.size(); i += 3) {
      const unsigned v = (static_cast<unsigned char>(data[i]) << 16) |
                         (static_cast<unsigned char>(data[i + 1]) << 8) |
                         static_cast<unsigned char>(data[i + 2]);
      out += k[v >> 18];
      out += k[(v >> 12) & 63];
      out += k[(v >> 6) & 63];
      out += k[v & 63];
    }
    if (i < data.size()) {
      unsigned v = static_cast<unsigned char>(data[i]) << 16;
      if (i + 1 < data.size()) v |= static_cast<unsigned char>(data[i + 1]) << 8;
      out += k[v >> 18];
      out += k[(v >> 12) & 63];
      out += i + 1 < data.size() ? k[(v >> 6) & 63] : '=';
      out += '=';
    }
    return out;
  }

  std::vector<Block> blocks_;
  std::string missing_note_;
};

// Index of the middle step of the longest run of steps in one periodic cycle whose flap rate
// has sign `sign` (-1: downstroke, the solver's d(flap)/dt < 0; +1: upstroke); -1 when there
// is none.
long mid_stroke(const std::vector<double>& flap_rate, int sign) {
  const long n = static_cast<long>(flap_rate.size());
  std::vector<int> moving(static_cast<std::size_t>(n));
  for (long k = 0; k < n; ++k) moving[static_cast<std::size_t>(k)] = sign * flap_rate[static_cast<std::size_t>(k)] > 0.0 ? 1 : 0;
  long best_start = -1, best_length = 0;
  for (long start = 0; start < n; ++start) {
    if (!moving[static_cast<std::size_t>(start)] || moving[static_cast<std::size_t>((start + n - 1) % n)]) continue;
    long length = 0;
    while (length < n && moving[static_cast<std::size_t>((start + length) % n)]) ++length;
    if (length > best_length) {
      best_length = length;
      best_start = start;
    }
  }
  if (best_start < 0) return n > 0 && std::count(moving.begin(), moving.end(), 1) == n ? 0 : -1;
  return (best_start + best_length / 2) % n;
}

// "a", "a and b", "a, b and c".
std::string join_words(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i)
    out += (i == 0 ? "" : i + 1 == items.size() ? " and " : ", ") + items[i];
  return out;
}

struct Simulated {
  Summary summary;
  History history;
};

Simulated simulate(const Design& d) {
  Simulated s;
  FlappingMAV mav(d);
  s.summary = mav.simulate(&s.history);
  return s;
}


// Runs the plotting script; returns "" or why it could not draw.
std::string run_plots(const ReportOptions& o, const std::string& script, const fs::path& run_dir,
                      const fs::path& report_dir) {
  if (!fs::exists(o.python)) return "the plotting tool " + o.python + " is not installed (apt-get install python3-matplotlib)";
  if (!fs::exists(script)) return "the plotting script " + script + " is missing";
  const fs::path log = report_dir / "data" / "plot_log.txt";
  const std::string cmd = "'" + o.python + "' '" + script + "' '" + run_dir.string() + "' '" +
                          report_dir.string() + "' > '" + log.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  if (status != 0) {
    std::istringstream in(read_file(log.string()).value_or(""));
    std::string last, line;
    while (std::getline(in, line))
      if (!line.empty()) last = line;
    return "the plotting script failed: " + (last.empty() ? "exit status " + std::to_string(status) : last);
  }
  return "";
}

// The means of the load plots, from the summary (the averaged cycles), as JSON.
std::string means_json(const Summary& summary) {
  return "{\"lift_N\": " + number_text(summary.mean.lift) + ", \"thrust_N\": " +
         number_text(summary.mean.thrust) + ", \"power_W\": " + number_text(summary.mean.power) + "}";
}

// How far `value` is inside the constraint's bound (negative: violated), in its units.
double constraint_margin(const study::Constraint& c, double value) {
  return c.is_lower_bound ? value - c.bound : c.bound - value;
}

// Where a constraint stands: "violated" outside its bound, "binding" within 0.1 % of it
// (of |bound|, or 1e-6 for a zero bound), "met" otherwise.
std::string constraint_status(const study::Constraint& c, double value) {
  const double margin = constraint_margin(c, value);
  if (!(margin >= 0.0)) return "violated";
  return margin <= 1e-3 * std::max(std::abs(c.bound), 1e-3) ? "binding" : "met";
}

}  // namespace

std::string default_plot_script() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && exe.parent_path().filename() == FLAPIR_INSTALLED_BIN_DIR) {
    const fs::path installed =
        exe.parent_path().parent_path() / FLAPIR_INSTALLED_SCRIPTS_DIR / "plot_report.py";
    if (fs::exists(installed, ec)) return installed.string();
  }
  return (fs::path(FLAPIR_SOURCE_SCRIPTS_DIR) / "plot_report.py").string();
}

ReportResult write_report(const std::string& run_dir_text, const ReportOptions& options) {
  const fs::path run_dir(run_dir_text);
  const RunSnapshot run = read_run(run_dir_text);
  const RunConfig& cfg = run.config;
  const study::FlappingProblem& problem = *run.problem;
  const Checkpoint& ck = run.checkpoint;
  if (options.point >= static_cast<int>(run.designs.size()))
    throw InputError((run_dir / "pareto.csv").string(), 0, "--point",
                     "there are " + std::to_string(run.designs.size()) + " designs (0 to " +
                         std::to_string(run.designs.size() - 1) + ")");
  const std::size_t point = options.point >= 0 ? static_cast<std::size_t>(options.point) : run.chosen;
  const opt::Individual& best = run.designs[point];
  const bool multi = cfg.objectives.size() > 1;

  const fs::path dir = options.output_dir.empty() ? run_dir / "report" : fs::path(options.output_dir);
  const fs::path data = dir / "data";
  std::error_code made;
  fs::create_directories(data, made);
  if (made) throw std::runtime_error("cannot create " + data.string() + ": " + made.message());
  for (const auto& entry : fs::directory_iterator(dir))  // pictures of an earlier report
    if (entry.path().extension() == ".png") fs::remove(entry.path());

  // The base design as a design vector, and both designs simulated for their histories.
  std::vector<double> base_x;
  for (const auto& v : cfg.variables) base_x.push_back(study::design_value(cfg.base, v.path));
  const Design best_design = problem.design_at(best.x);
  for (const Design* d : {&best_design, &cfg.base})  // both histories are simulated below
    io::check_history_size(*d, {}, (run_dir / (d == &cfg.base ? "base_design.yaml" : "best.yaml")).string());
  const Simulated sb = simulate(best_design), s0 = simulate(cfg.base);
  const opt::Evaluation base_eval = problem.evaluation_of(s0.summary);
  write_file_atomically((data / "best_history.csv").string(), history_csv(sb.history));
  write_file_atomically((data / "base_history.csv").string(), history_csv(s0.history));

  // Spanwise lift at mid-downstroke and mid-upstroke of the last cycle.
  const std::string wing = cfg.base.wings[0].name;
  std::string phases;
  {
    std::ostringstream csv;
    csv << "r_m";
    std::vector<std::vector<double>> cols;
    for (const auto* s : {&sb, &s0}) {
      const History& h = s->history;
      const std::size_t per_cycle = static_cast<std::size_t>(
          (s == &sb ? best_design : cfg.base).simulation.steps_per_cycle);
      const std::size_t first = h.rows() - per_cycle;
      const std::vector<double> rate = h.column(wing + ".flap_rate_deg_s"), phase_of = h.column("phase");
      const std::vector<double> cycle_rate(rate.begin() + static_cast<long>(first), rate.end());
      for (const int sign : {-1, 1}) {
        long k = mid_stroke(cycle_rate, sign);
        if (k < 0) k = static_cast<long>(per_cycle) * (sign < 0 ? 1 : 3) / 4;  // no flapping
        const std::size_t row = first + static_cast<std::size_t>(k);
        std::vector<double> c;
        for (std::size_t i = 0; i < h.radii_m.size(); ++i) c.push_back(h.lift_per_span[row * h.radii_m.size() + i]);
        cols.push_back(c);
        phases += (phases.empty() ? "" : ", ") + std::string(s == &sb ? "best " : "base ") +
                  (sign < 0 ? "mid-downstroke" : "mid-upstroke") + " at phase " + display(phase_of[row]);
      }
    }
    csv << ",best_downstroke_N_per_m,best_upstroke_N_per_m,base_downstroke_N_per_m,base_upstroke_N_per_m\n";
    // Best and base share the element layout when the element count is not a variable.
    const std::vector<double>& r = sb.history.radii_m;
    const bool same = s0.history.radii_m == r;
    for (std::size_t i = 0; i < r.size(); ++i) {
      csv << number_text(r[i]) << ',' << number_text(cols[0][i]) << ',' << number_text(cols[1][i]) << ','
          << (same ? number_text(cols[2][i]) : "nan") << ',' << (same ? number_text(cols[3][i]) : "nan") << '\n';
    }
    write_file_atomically((data / "spanwise.csv").string(), csv.str());
  }
  {
    std::ostringstream js;
    js << "{\"wing\": \"" << wing << "\", \"point\": " << point << ", \"objectives\": [";
    for (std::size_t k = 0; k < cfg.objectives.size(); ++k)
      js << (k ? ", " : "") << "{\"output\": \"" << cfg.objectives[k].output << "\", \"goal\": \""
         << (cfg.objectives[k].maximize ? "maximize" : "minimize") << "\"}";
    js << "], \"constraints\": [";
    for (std::size_t k = 0; k < cfg.constraints.size(); ++k)
      js << (k ? ", " : "") << "{\"output\": \"" << cfg.constraints[k].output << "\", \"bound\": "
         << number_text(cfg.constraints[k].bound) << ", \"min\": "
         << (cfg.constraints[k].is_lower_bound ? "true" : "false") << "}";
    js << "], \"best_means\": " << means_json(sb.summary) << ", \"base_means\": " << means_json(s0.summary)
       << ", \"phases\": \"" << phases << "\"}\n";
    write_file_atomically((data / "plot.json").string(), js.str());
  }

  ReportResult result;
  result.directory = dir.string();
  result.plot_script = options.plot_script.empty() ? default_plot_script() : options.plot_script;
  result.plot_error = run_plots(options, result.plot_script, run_dir, dir);

  Document doc;
  const std::string title = "FlapIR optimisation report: " + run_dir.filename().string();
  doc.heading(title, 1);
  std::string state = run.state;
  if (state == "running") state = "still running (this report is of generation " + std::to_string(ck.state.generation) + ")";
  if (state == "stopped") state = "stopped without finishing (killed or crashed); `flapir resume` continues it";
  if (state == "interrupted") state = "interrupted (SIGINT/SIGTERM); `flapir resume` continues it";
  if (state == "failed") state = "failed: " + run.failure + "; `flapir resume` continues it once the cause is fixed";
  doc.paragraph("Run directory `" + run_dir.string() + "`, reported from its checkpoint after generation " +
                std::to_string(ck.state.generation) + " and its logs; the run " + state + ".");

  // The answer first: the design, feasible or not, its objectives against the base design,
  // and which constraints bind.
  const std::string best_label = multi ? "chosen" : "best";
  doc.heading(multi ? "Answer: the chosen Pareto design (row " + std::to_string(point) + " of pareto.csv, " +
                          std::to_string(run.designs.size()) + " designs, rows from 0)"
                    : "Answer: the best design");
  std::vector<std::string> base_violated, binding;
  for (std::size_t k = 0; k < cfg.constraints.size(); ++k) {
    const auto& c = cfg.constraints[k];
    const std::string bound = c.output + (c.is_lower_bound ? " >= " : " <= ") + display(c.bound, unit_of(c.output));
    if (!base_eval.ok || constraint_status(c, problem.constraint_output(k, base_eval)) == "violated")
      base_violated.push_back(bound);
    if (best.evaluation.ok && constraint_status(c, problem.constraint_output(k, best.evaluation)) == "binding")
      binding.push_back(bound);
  }
  std::string answer;
  if (!best.evaluation.ok) {
    answer = "**No design could be evaluated:** " + best.evaluation.failure + ".";
  } else if (!best.evaluation.feasible()) {
    answer = "**No feasible design was found.** The design shown violates the constraints least (total scaled violation " +
             display(best.evaluation.violation()) + ").";
  } else {
    answer = "**The " + best_label + " design is feasible.**";
    for (std::size_t k = 0; k < cfg.objectives.size(); ++k) {
      const std::string& o = cfg.objectives[k].output;
      answer += std::string(k ? ";" : "") + " " + o + " " +
                display(problem.objective_value(k, best.evaluation), unit_of(o)) + " (" +
                (cfg.objectives[k].maximize ? "maximised" : "minimised") + ")";
    }
    answer += ".";
  }
  if (!cfg.constraints.empty() && best.evaluation.feasible())
    answer += binding.empty() ? " No constraint binds." : " Binding constraints (within 0.1 % of the bound): " + join_words(binding) + ".";
  if (!base_eval.ok)
    answer += " The base design could not be evaluated (" + base_eval.failure + "): there is no baseline to compare with.";
  else if (!base_violated.empty())
    answer += " **The base design is infeasible** (it violates " + join_words(base_violated) +
              "), so the change against it is not a like-for-like gain.";
  doc.paragraph(answer);
  std::vector<std::vector<std::string>> objs = {{"objective", "goal", best_label, "base design", "change"}};
  for (std::size_t k = 0; k < cfg.objectives.size(); ++k) {
    const std::string unit = unit_of(cfg.objectives[k].output);
    const double b = problem.objective_value(k, best.evaluation), o = problem.objective_value(k, base_eval);
    objs.push_back({"`" + cfg.objectives[k].output + "`", cfg.objectives[k].maximize ? "maximize" : "minimize",
                    display(b, unit), display(o, unit) + (base_violated.empty() ? "" : " (infeasible)"),
                    display(b - o, unit)});
  }
  doc.table(objs);
  if (!cfg.constraints.empty()) {
    std::vector<std::vector<std::string>> cons = {
        {"constraint", "bound", best_label, "margin", "status", "base design", "base margin", "base status"}};
    for (std::size_t k = 0; k < cfg.constraints.size(); ++k) {
      const auto& c = cfg.constraints[k];
      const std::string unit = unit_of(c.output);
      const double b = problem.constraint_output(k, best.evaluation), o = problem.constraint_output(k, base_eval);
      cons.push_back({"`" + c.output + "`", std::string(c.is_lower_bound ? ">= " : "<= ") + display(c.bound, unit),
                      display(b, unit), display(constraint_margin(c, b), unit), constraint_status(c, b),
                      display(o, unit), display(constraint_margin(c, o), unit), constraint_status(c, o)});
    }
    doc.table(cons);
    doc.paragraph("A margin is how far the output is inside its bound (negative: violated); binding: within 0.1 % of the bound.");
  }
  if (ck.refinement && !multi)
    doc.paragraph("The NLopt refinement changed the objective by " +
                  display(problem.objective_value(0, ck.refinement->best) - problem.objective_value(0, ck.refinement->start),
                          unit_of(cfg.objectives[0].output)) +
                  (ck.refinement->improved ? "." : " (no gain: the DE's best stands)."));
  if (multi)
    doc.paragraph(options.point >= 0 ? "Chosen with `--point`."
                                     : "The compromise point: nearest the ideal point with each objective scaled over the front (best.yaml).");

  doc.heading("Design variables");
  std::vector<std::vector<std::string>> vars = {{"variable", "lower bound", best_label, "upper bound", "base design", "note"}};
  for (std::size_t i = 0; i < cfg.variables.size(); ++i) {
    const auto& v = cfg.variables[i];
    const std::string unit = unit_of(v.path);
    const double span = v.upper - v.lower, x = best.x[i];
    std::string note;
    if (x - v.lower <= 1e-3 * span) note = "**at the lower bound**";
    if (v.upper - x <= 1e-3 * span) note = "**at the upper bound**";
    vars.push_back({"`" + v.path + "`", display(v.lower, unit), display(x, unit), display(v.upper, unit),
                    display(base_x[i], unit), note});
  }
  doc.table(vars);
  doc.paragraph(point == run.chosen
                    ? "`best.yaml` in the run directory is this design as a design file (`flapir simulate` runs it as it is)."
                    : "`best.yaml` in the run directory holds row " + std::to_string(run.chosen) +
                          " (the compromise point), not this design.");

  doc.heading("Run");
  const int refine_evals = ck.refinement ? ck.refinement->evaluations : 0;
  const double rate = static_cast<double>(ck.state.evaluations + refine_evals) / std::max(ck.wall_time_s, 1e-9);
  const opt::DeSettings& de = run.settings;  // (the optimiser the run started with)
  const opt::DifferentialEvolution optimiser(*run.problem, run.settings);
  std::string algorithm;
  if (optimiser.shrinks()) {
    const bool nonlinear = de.algorithm == opt::Algorithm::kLshadeNlpsr;
    algorithm = std::string(opt::algorithm_title(de.algorithm)) +
                " (success-history adaptation of F and CR, current-to-pbest/1 with an archive), "
                "population " +
                std::to_string(optimiser.population_size()) +
                (nonlinear ? " shrinking on NL-SHADE-RSP's curve to " : " shrinking linearly to ") +
                std::to_string(opt::DifferentialEvolution::kMinPopulation) + " over " +
                std::to_string(optimiser.budget()) + " evaluations (now " +
                std::to_string(ck.state.population.size()) + ")";
  } else {
    const char* name = de.algorithm == opt::Algorithm::kDemo
                           ? "DEMO (Pareto-based DE, last front cut by hypervolume contribution), "
                       : multi ? "GDE3 (Pareto-based DE, last front cut by crowding), "
                               : "Differential Evolution ";
    algorithm = std::string(name) +
                strategy_name(de.strategy) + ", " + crossover_name(de.crossover) + " crossover" +
                (de.self_adaptive ? ", self-adaptive F and CR (jDE; initial F " + display(de.f) + ", CR " + display(de.cr) + ")"
                                  : ", F " + display(de.f) + ", CR " + display(de.cr)) +
                ", population " + std::to_string(ck.state.population.size()) +
                (multi ? ", archive of " + std::to_string(ck.state.archive.size()) + " designs" : "");
  }
  std::string limits;
  if (ck.max_generations > 0) limits += std::to_string(ck.max_generations) + " generations";
  if (ck.max_evaluations > 0) limits += (limits.empty() ? "" : ", ") + std::to_string(ck.max_evaluations) + " evaluations";
  if (de.tolerance > 0) limits += (limits.empty() ? "" : ", ") + std::string("tolerance ") + display(de.tolerance);
  doc.table({{"item", "value"},
             {"run file", run.run_file.empty() ? "(unknown)" : "`" + run.run_file + "`"},
             {"base design", "`" + run.design_file + "`"},
             {"launched (UTC)", run.launched.empty() ? "(unknown)" : run.launched},
             {"state", state},
             {"stop reason", ck.state.stop_reason.empty() ? "none yet" : ck.state.stop_reason},
             {"algorithm", algorithm},
             {"seed", std::to_string(de.seed)},
             {"limits", limits},
             {"generations done", std::to_string(ck.state.generation)},
             {"evaluations (DE)", std::to_string(ck.state.evaluations)},
             {"evaluations (refinement)", std::to_string(refine_evals)},
             {"wall time", display(ck.wall_time_s, "s")},
             {"evaluations per second", display(rate)},
             {"sessions", std::to_string(ck.sessions) + (ck.sessions > 1 ? " (resumed " + std::to_string(ck.sessions - 1) + " times)" : " (never resumed)")}},
            false);

  doc.heading("NLopt refinement");
  if (ck.refinement) {
    const opt::RefinementResult& r = *ck.refinement;
    const std::string unit = unit_of(cfg.objectives[0].output);
    std::vector<std::vector<std::string>> rows = {
        {"item", "value"},
        {"algorithm", r.algorithm + (multi ? " (epsilon constraint: the first objective improved, the others held)" : "")},
        {"evaluations", std::to_string(r.evaluations)},
        {"NLopt result", r.nlopt_result},
        {"objective before", display(problem.objective_value(0, r.start), unit)},
        {"objective after", display(problem.objective_value(0, r.best), unit)},
        {"gain", display(problem.objective_value(0, r.best) - problem.objective_value(0, r.start), unit)}};
    for (std::size_t k = 1; k < cfg.objectives.size(); ++k) {
      const std::string& output = cfg.objectives[k].output;
      rows.push_back({"`" + output + "` held: before, after",
                      display(problem.objective_value(k, r.start), unit_of(output)) + ", " +
                          display(problem.objective_value(k, r.best), unit_of(output))});
    }
    rows.push_back({"improved", r.improved ? (multi ? "yes (the refined design joins the front and is best.yaml)" : "yes")
                                           : (multi ? "no (the compromise point stands)" : "no (the DE's best stands)")});
    doc.table(rows, false);
  } else {
    doc.paragraph(cfg.refine ? "Not run yet: it follows the last generation." : "Disabled in the run file.");
  }

  doc.heading("Convergence");
  doc.picture("convergence.png", "Best and population mean of each objective against evaluations, and the feasible fraction of the population");
  doc.heading("Pareto front");
  if (multi) {
    doc.picture("pareto.png", "The archive's non-dominated designs, every pair of objectives; the reported design is marked");
    // The front as a table, sorted by the first objective.
    std::vector<std::size_t> order(run.designs.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    const auto value = [&](std::size_t i, std::size_t k) { return problem.objective_value(k, run.designs[i].evaluation); };
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return value(a, 0) < value(b, 0); });
    std::vector<std::string> header = {"row"};
    for (const auto& o : cfg.objectives) header.push_back("`" + o.output + "`");
    for (const auto& v : cfg.variables) header.push_back("`" + v.path + "`");
    header.push_back("");
    std::vector<std::vector<std::string>> front = {header};
    for (const std::size_t i : order) {
      std::vector<std::string> row = {std::to_string(i)};
      for (std::size_t k = 0; k < cfg.objectives.size(); ++k) row.push_back(display(value(i, k), unit_of(cfg.objectives[k].output)));
      for (std::size_t v = 0; v < cfg.variables.size(); ++v) row.push_back(display(run.designs[i].x[v], unit_of(cfg.variables[v].path)));
      row.push_back(i == point ? "**reported**" : i == run.chosen ? "compromise" : "");
      front.push_back(row);
    }
    doc.paragraph("The " + std::to_string(run.designs.size()) + " designs of the front, sorted by " + cfg.objectives[0].output +
                  " (row: the row of pareto.csv; `flapir report RUN_DIR --point ROW -o DIR` reports another one).");
    doc.table(front);
  } else {
    doc.paragraph("One objective: the front is the single best design.");
  }
  doc.heading("Kinematics over one cycle");
  doc.picture("kinematics.png", "Flap, sweep, root pitch and tip pitch of the reported design over its last simulated cycle, against the base design");
  doc.heading("Loads over one cycle");
  doc.picture("loads.png", "Lift, thrust and aerodynamic power of the vehicle (both wings) over one cycle, reported design against base design; means from the summaries, constraint bounds dashed");
  doc.heading("Spanwise lift");
  doc.picture("spanwise.png", "Lift per unit span of the right wing at mid-downstroke and mid-upstroke (" + phases + ")");
  doc.heading("Files");
  doc.paragraph("Data behind the pictures: `data/` beside this report (`best_history.csv`, `base_history.csv`, `spanwise.csv`, `plot.json`); "
                "logs: `fitness.csv`, `evaluations.csv`, `pareto.csv`, `status.yaml` in the run directory. "
                "Pictures drawn by `" + result.plot_script + "` with `" + options.python + "`.");
  doc.set_missing_note(result.plot_error.empty() ? "the plotting script did not write it" : result.plot_error);

  for (const char* p : {"convergence.png", "pareto.png", "kinematics.png", "loads.png", "spanwise.png"}) {
    if (!multi && std::string(p) == "pareto.png") continue;
    (fs::exists(dir / p) ? result.pictures : result.missing).push_back(p);
  }
  write_file_atomically((dir / "report.md").string(), doc.markdown(dir));
  write_file_atomically((dir / "report.html").string(), doc.html(dir, title));
  return result;
}

}  // namespace flapir::run
