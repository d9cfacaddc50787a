// The review page (HTML, CSS and JavaScript in one document; no outside resources), served by
// ReviewServer. It reads its token from its own URL and sends it with every request.
//
// Keyboard: arrows or h/j/k/l move through the grid, Enter or o opens the sample, a accepts,
// r rejects, u clears the verdict, n edits the note (Enter in the note saves it), Escape goes
// back to the grid, / edits the filter (a query, as `freehoi query --where`).
#pragma once

#include <string>

namespace freehoi {

const std::string& review_page_html();

}  // namespace freehoi
