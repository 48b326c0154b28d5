#include "apps/output_table.hpp"

#include "apps/cli.hpp"

#include <cstdio>

namespace flowarrest::cli {

namespace {

std::string exact_text(const Field& f) {
    if (const auto* d = std::get_if<double>(&f))
        return format_number(*d);
    if (const auto* l = std::get_if<long>(&f))
        return std::to_string(*l);
    if (const auto* s = std::get_if<std::string>(&f))
        return *s;
    return "NA";
}

std::string display_text(const Field& f, int significant) {
    if (const auto* d = std::get_if<double>(&f)) {
        format_number(*d); // refuses non-finite values
        char buffer[48];
        std::snprintf(buffer, sizeof buffer, "%.*g", significant, *d);
        return buffer;
    }
    if (std::holds_alternative<Undefined>(f))
        return "--";
    return exact_text(f);
}

std::string json_string(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\')
            out += '\\';
        if (c == '\t') {
            out += "\\t";
            continue;
        }
        out += c;
    }
    return out + "\"";
}

std::string latex_escape(const std::string& s) {
    std::string out;
    for (char c : s) {
        if (c == '_' || c == '%' || c == '&' || c == '#')
            out += '\\';
        out += c;
    }
    return out;
}

} // namespace

std::string render_tsv(const OutputTable& table, const std::string& header_comment) {
    std::string out;
    if (!header_comment.empty())
        out += "# " + header_comment + "\n";
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
        if (c)
            out += '\t';
        out += table.columns[c];
    }
    out += '\n';
    for (const auto& row : table.rows) {
        for (std::size_t c = 0; c < row.size(); ++c) {
            if (c)
                out += '\t';
            out += exact_text(row[c]);
        }
        out += '\n';
    }
    return out;
}

std::string render_json(const OutputTable& table) {
    std::string out = "[\n";
    for (std::size_t r = 0; r < table.rows.size(); ++r) {
        out += "  {";
        for (std::size_t c = 0; c < table.columns.size(); ++c) {
            const Field& f = table.rows[r][c];
            if (c)
                out += ", ";
            out += json_string(table.columns[c]);
            out += ": ";
            if (std::holds_alternative<std::string>(f))
                out += json_string(std::get<std::string>(f));
            else if (std::holds_alternative<Undefined>(f))
                out += "null";
            else
                out += exact_text(f);
        }
        out += r + 1 < table.rows.size() ? "},\n" : "}\n";
    }
    return out + "]\n";
}

std::string render_markdown(const OutputTable& table, int significant) {
    std::string out = "|";
    for (const auto& c : table.columns) {
        out += ' ';
        out += c;
        out += " |";
    }
    out += "\n|";
    for (std::size_t c = 0; c < table.columns.size(); ++c)
        out += "---|";
    out += '\n';
    for (const auto& row : table.rows) {
        out += '|';
        for (const auto& f : row) {
            out += ' ';
            out += display_text(f, significant);
            out += " |";
        }
        out += '\n';
    }
    return out;
}

std::string render_latex(const OutputTable& table, int significant) {
    std::string out = "\\begin{tabular}{" + std::string(table.columns.size(), 'r') + "}\n\\hline\n";
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
        if (c)
            out += " & ";
        out += latex_escape(table.columns[c]);
    }
    out += " \\\\\n\\hline\n";
    for (const auto& row : table.rows) {
        for (std::size_t c = 0; c < row.size(); ++c) {
            if (c)
                out += " & ";
            out += latex_escape(display_text(row[c], significant));
        }
        out += " \\\\\n";
    }
    return out + "\\hline\n\\end{tabular}\n";
}

} // namespace flowarrest::cli
