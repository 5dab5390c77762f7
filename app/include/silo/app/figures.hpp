// Figures of a self-contained HTML page: each drawn by gnuplot (Debian's gnuplot-nox, installed by
// scripts/install-deps.sh) as SVG text to inline in the page. The figure's data (.dat) and script
// (.gp) stay beside its .svg in the plots folder, so that it can be redrawn or restyled.
#pragma once

#include <filesystem>
#include <string>

namespace silo::app {

struct Figure {
  std::string id;  ///< file stem in the plots folder and HTML anchor
  std::string caption;
  std::string svg;    ///< the inline SVG (no XML prolog); empty when it could not be drawn
  std::string error;  ///< why it was not drawn
};

class FigureDrawer {
public:
  /// Creates `plots` (and its parents) if missing; checks once whether gnuplot is on the PATH.
  explicit FigureDrawer(std::filesystem::path plots);

  /// Writes plots/ID.dat (`data_text`) and plots/ID.gp (the SVG terminal, `set datafile separator
  /// ','`, a grid, the variable `data` naming the .dat file, then `script_body`), runs gnuplot on it
  /// and returns the figure. Without gnuplot, or when it fails, `svg` is empty and `error` says why.
  Figure draw(const std::string& id, const std::string& caption, const std::string& data_text,
              const std::string& script_body);

  unsigned int drawn() const { return drawn_; }  ///< figures drawn so far

private:
  std::filesystem::path plots_;
  bool gnuplot_ = false;
  unsigned int drawn_ = 0;
};

/// `p` in single quotes for a shell or a gnuplot script (embedded single quotes escaped for sh).
std::string quoted_path(const std::filesystem::path& p);

}  // namespace silo::app
