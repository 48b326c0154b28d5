#pragma once
// table_io: reads the plain-text inputs of postprocess. Accepted forms:
//   - numbers one per line (a single column, named "t");
//   - TSV or CSV (the delimiter is found on the first data line: tab, else comma, else spaces);
//   - column names from a first line "# name<TAB>name..." or from a plain header line
//     (a first line with a non-numeric field); without names, columns are "1", "2", ...
// Other lines starting with '#' and blank lines are skipped. A column may hold words (such as
// postprocess's own status column); it is an error, naming the source, line and column, only
// when a command reads it as numbers. "NA" reads as a missing value (NaN in values, see
// missing()); inf and nan are errors. Throws flowarrest::IoError.
#include <istream>
#include <string>
#include <vector>

namespace flowarrest::cli {

struct Table {
    std::string source;                      // file name, or "-" for stdin
    std::vector<std::string> columns;        // names
    std::vector<std::vector<double>> values; // values[column][row]
    std::vector<long> lines;                 // input line of each row, for messages
    // Per column: the first field that is not a number (or empty), with its row.
    std::vector<std::string> first_bad_text;
    std::vector<long> first_bad_row; // -1: every field is a number or NA
    std::size_t rows() const { return lines.size(); }
    // Index of a column, or -1.
    long find(const std::string& name) const;
    // The column's values (NaN for NA); throws IoError naming the source and the columns it
    // has when it is absent, and the line when a field is not a number.
    const std::vector<double>& column(const std::string& name) const;
    static bool missing(double v) { return v != v; }
};

Table read_table(std::istream& in, const std::string& source);
// "-" reads stdin.
Table read_table_file(const std::string& path);

// Parses a whole field as a double; false when it is not one (also on overflow).
bool parse_number(const std::string& field, double& value);

} // namespace flowarrest::cli
