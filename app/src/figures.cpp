#include "silo/app/figures.hpp"

#include "silo/app/atomic_file.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace silo::app {

namespace fs = std::filesystem;

namespace {

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const char* terminal =
    "set terminal svg size 760,420 dynamic enhanced font 'sans,12' background rgb 'white'\n";

}  // namespace

std::string quoted_path(const fs::path& p) {
  std::string out = "'";
  for (char c : p.string()) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

FigureDrawer::FigureDrawer(fs::path plots) : plots_(std::move(plots)) {
  fs::create_directories(plots_);
  gnuplot_ = std::system("command -v gnuplot > /dev/null 2>&1") == 0;
}

Figure FigureDrawer::draw(const std::string& id, const std::string& caption, const std::string& data_text,
                          const std::string& script_body) {
  Figure f{id, caption, {}, {}};
  const fs::path data = fs::absolute(plots_ / (id + ".dat"));
  const fs::path svg = fs::absolute(plots_ / (id + ".svg"));
  const fs::path script = fs::absolute(plots_ / (id + ".gp"));
  write_atomically(data, [&](std::ostream& o) { o << data_text; });
  write_atomically(script, [&](std::ostream& o) {
    o << terminal << "set output " << quoted_path(svg)
      << "\nset datafile separator ','\nset grid\nset key outside right top\n"
      << "data = " << quoted_path(data) << "\n"
      << script_body;
  });
  if (!gnuplot_) {
    f.error =
        "gnuplot is not installed (Debian package gnuplot-nox; scripts/install-deps.sh installs it): the "
        "figure's data and script are in plots/" +
        id + ".dat and .gp";
    return f;
  }
  const fs::path log = script.string() + ".log";
  const std::string command = "gnuplot " + quoted_path(script) + " > " + quoted_path(log) + " 2>&1";
  if (std::system(command.c_str()) != 0 || !fs::exists(svg)) {
    f.error = "gnuplot failed on " + script.filename().string() + ": " + read_text(log);
    return f;
  }
  const std::string text = read_text(svg);
  const std::size_t start = text.find("<svg");  // inline SVG: no XML prolog, no DOCTYPE
  if (start == std::string::npos) {
    f.error = "gnuplot wrote no SVG element into " + svg.filename().string();
    return f;
  }
  f.svg = text.substr(start);
  ++drawn_;
  return f;
}

}  // namespace silo::app
