#pragma once
// Minimal reader for the reference TSV files in tests/data (header line, then rows).
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace flowarrest::testing {

struct Table {
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;
    std::vector<double> column(const std::string& name) const {
        for (std::size_t c = 0; c < header.size(); ++c)
            if (header[c] == name) {
                std::vector<double> out;
                for (const auto& r : rows)
                    out.push_back(std::stod(r[c]));
                return out;
            }
        throw std::runtime_error("no column " + name);
    }
    std::vector<std::string> text(const std::string& name) const {
        for (std::size_t c = 0; c < header.size(); ++c)
            if (header[c] == name) {
                std::vector<std::string> out;
                for (const auto& r : rows)
                    out.push_back(r[c]);
                return out;
            }
        throw std::runtime_error("no column " + name);
    }
};

// The tab-separated fields of one line (a trailing newline stays on the last field).
inline std::vector<std::string> tab_fields(const std::string& line) {
    std::vector<std::string> out;
    std::stringstream ss(line);
    std::string field;
    while (std::getline(ss, field, '\t'))
        out.push_back(field);
    return out;
}

inline Table read_tsv(const std::string& path) {
    std::ifstream in(path);
    if (!in)
        throw std::runtime_error("cannot open " + path);
    Table table;
    std::string line;
    std::getline(in, line);
    table.header = tab_fields(line);
    while (std::getline(in, line))
        if (!line.empty())
            table.rows.push_back(tab_fields(line));
    return table;
}

#ifdef FLOWARREST_TEST_DATA_DIR
inline std::string data_path(const std::string& name) {
    return std::string(FLOWARREST_TEST_DATA_DIR) + "/" + name;
}
#endif

} // namespace flowarrest::testing
