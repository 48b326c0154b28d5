#pragma once
// output_table: the tables the apps print, in TSV (default; numbers shortest-exact), JSON,
// Markdown or LaTeX (for papers: numbers to a few significant digits).
#include <string>
#include <variant>
#include <vector>

namespace flowarrest::cli {

// A cell: a number, an integer, a word, or "undefined" (NA in TSV, null in JSON, -- in papers).
struct Undefined {};
using Field = std::variant<double, long, std::string, Undefined>;

struct OutputTable {
    std::vector<std::string> columns;
    std::vector<std::vector<Field>> rows;
};

std::string render_tsv(const OutputTable& table, const std::string& header_comment);
std::string render_json(const OutputTable& table);
// significant: digits for doubles (integers and words as they are).
std::string render_markdown(const OutputTable& table, int significant = 4);
std::string render_latex(const OutputTable& table, int significant = 4);

} // namespace flowarrest::cli
