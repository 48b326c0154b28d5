#include "apps/table_io.hpp"

#include "common/errors.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

namespace flowarrest::cli {

namespace {

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos)
        return "";
    const auto e = s.find_last_not_of(" \t\r");
    return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line, char delimiter) {
    std::vector<std::string> out;
    if (delimiter == ' ') {
        std::istringstream in(line);
        std::string field;
        while (in >> field)
            out.push_back(field);
        return out;
    }
    std::string field;
    std::istringstream in(line);
    while (std::getline(in, field, delimiter))
        out.push_back(trim(field));
    if (!line.empty() && line.back() == delimiter)
        out.push_back("");
    return out;
}

char detect_delimiter(const std::string& line) {
    if (line.find('\t') != std::string::npos)
        return '\t';
    if (line.find(',') != std::string::npos)
        return ',';
    return ' ';
}

} // namespace

bool parse_number(const std::string& field, double& value) {
    if (field.empty())
        return false;
    errno = 0;
    char* end = nullptr;
    value = std::strtod(field.c_str(), &end);
    return end == field.c_str() + field.size() && errno != ERANGE;
}

long Table::find(const std::string& name) const {
    for (std::size_t c = 0; c < columns.size(); ++c)
        if (columns[c] == name)
            return static_cast<long>(c);
    return -1;
}

const std::vector<double>& Table::column(const std::string& name) const {
    const long c = find(name);
    if (c < 0) {
        std::string have;
        for (const auto& n : columns)
            have += (have.empty() ? "" : ", ") + n;
        throw InputError(source + ": no column '" + name + "' (columns: " + have + ")");
    }
    const auto k = static_cast<std::size_t>(c);
    if (first_bad_row[k] >= 0)
        throw InputError(source + ":" +
                      std::to_string(lines[static_cast<std::size_t>(first_bad_row[k])]) +
                      ": column '" + name + "': '" + first_bad_text[k] + "' is not a number");
    return values[k];
}

Table read_table(std::istream& in, const std::string& source) {
    Table table;
    table.source = source;
    std::string raw;
    long line_number = 0;
    bool first_content = true;
    char delimiter = 0;
    std::vector<std::string> pending_names; // from a "# name..." first line
    while (std::getline(in, raw)) {
        ++line_number;
        const std::string line = trim(raw);
        if (line.empty())
            continue;
        if (line[0] == '#') {
            if (first_content && table.columns.empty() && pending_names.empty() &&
                line.find('\t') != std::string::npos) {
                const std::string rest = trim(line.substr(1));
                pending_names = split(rest, '\t');
            }
            first_content = false;
            continue;
        }
        if (delimiter == 0)
            delimiter = detect_delimiter(line);
        const auto fields = split(line, delimiter);
        if (table.columns.empty()) {
            // Header line: the first data-looking line with a non-numeric field.
            bool numeric = true;
            double v;
            for (const auto& f : fields)
                numeric = numeric && parse_number(f, v);
            if (!numeric && pending_names.empty()) {
                table.columns = fields;
                table.values.assign(fields.size(), {});
                table.first_bad_row.assign(fields.size(), -1);
                table.first_bad_text.assign(fields.size(), "");
                first_content = false;
                continue;
            }
            if (!pending_names.empty()) {
                table.columns = pending_names;
            } else if (fields.size() == 1) {
                table.columns = {"t"};
            } else {
                for (std::size_t c = 0; c < fields.size(); ++c)
                    table.columns.push_back(std::to_string(c + 1));
            }
            table.values.assign(table.columns.size(), {});
        }
        if (table.first_bad_row.empty()) {
            table.first_bad_row.assign(table.columns.size(), -1);
            table.first_bad_text.assign(table.columns.size(), "");
        }
        first_content = false;
        if (fields.size() != table.columns.size())
            throw InputError(source + ":" + std::to_string(line_number) + ": " +
                          std::to_string(fields.size()) + " fields, expected " +
                          std::to_string(table.columns.size()));
        for (std::size_t c = 0; c < fields.size(); ++c) {
            double v = 0.0;
            if (fields[c] == "NA") {
                v = std::numeric_limits<double>::quiet_NaN();
            } else if (!parse_number(fields[c], v)) {
                if (table.first_bad_row[c] < 0) {
                    table.first_bad_row[c] = static_cast<long>(table.lines.size());
                    table.first_bad_text[c] = fields[c];
                }
                v = 0.0;
            } else if (!std::isfinite(v))
                throw InputError(source + ":" + std::to_string(line_number) + ": column '" +
                              table.columns[c] + "': " + fields[c] + " is not finite");
            table.values[c].push_back(v);
        }
        table.lines.push_back(line_number);
    }
    if (in.bad())
        throw InputError(source + ": read error");
    if (table.rows() == 0)
        throw InputError(source + ": no data rows");
    return table;
}

Table read_table_file(const std::string& path) {
    if (path == "-")
        return read_table(std::cin, "-");
    std::ifstream in(path);
    if (!in)
        throw InputError(path + ": cannot open for reading");
    return read_table(in, path);
}

} // namespace flowarrest::cli
