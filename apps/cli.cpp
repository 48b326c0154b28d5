#include "apps/cli.hpp"

#include "common/errors.hpp"

#include <boost/program_options/errors.hpp>

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace flowarrest::cli {

void print_error(const std::string& program, const std::string& message) {
    std::string one_line = message;
    for (auto& c : one_line)
        if (c == '\n')
            c = ' ';
    std::fprintf(stderr, "%s: error: %s\n", program.c_str(), one_line.c_str());
}

std::string format_number(double value) {
    if (!std::isfinite(value))
        throw NumericalError("internal error: a non-finite value reached the output");
    // Shortest representation that reads back to the same double.
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    return std::string(buffer, result.ptr);
}

void write_output(const std::string& path, const std::string& text) {
    if (path == "-") {
        std::cout << text;
        std::cout.flush();
        if (!std::cout)
            throw IoError("stdout: write failed");
        return;
    }
    const std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out)
            throw IoError(tmp + ": cannot open for writing");
        out << text;
        out.flush();
        if (!out) {
            std::filesystem::remove(tmp);
            throw IoError(tmp + ": write failed");
        }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        std::filesystem::remove(tmp);
        throw IoError(path + ": cannot rename " + tmp + ": " + ec.message());
    }
}

std::string_view placeholder_in(std::string_view text) {
    for (std::size_t open = text.find('%'); open != std::string_view::npos;
         open = text.find('%', open + 1)) {
        std::size_t end = open + 1;
        while (end < text.size() && (std::isalnum(static_cast<unsigned char>(text[end])) ||
                                     text[end] == '_'))
            ++end;
        if (end > open + 1 && end < text.size() && text[end] == '%')
            return text.substr(open, end - open + 1);
    }
    return {};
}

int run_main(const std::string& program, int (*body)(int, char**), int argc, char** argv) {
    try {
        // Boost.Program_options loops forever formatting an error about a token that holds one
        // of its own placeholders (found by the scene fuzzer): refuse such arguments first.
        for (int i = 1; i < argc; ++i)
            if (const auto p = placeholder_in(argv[i]); !p.empty())
                throw UsageError("argument " + std::to_string(i) + " ('" + argv[i] +
                                 "'): a %name% sequence (" + std::string(p) +
                                 ") is not accepted in arguments");
        return body(argc, argv);
    } catch (const UsageError& e) {
        print_error(program, e.what());
        return kExitUsage;
    } catch (const boost::program_options::error& e) {
        print_error(program, e.what());
        return kExitUsage;
    } catch (const ConfigError& e) {
        print_error(program, e.what());
        return kExitUsage;
    } catch (const InputError& e) { // bad input file: like a bad option
        print_error(program, e.what());
        return kExitUsage;
    } catch (const IoError& e) {
        print_error(program, e.what());
        return kExitRuntime;
    } catch (const NumericalError& e) {
        print_error(program, e.what());
        return kExitRuntime;
    } catch (const std::exception& e) {
        print_error(program, e.what());
        return kExitRuntime;
    }
}

} // namespace flowarrest::cli
