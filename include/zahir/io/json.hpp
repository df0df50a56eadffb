#pragma once
// A small streaming JSON writer for the CLI's machine-readable output (one object, pretty-printed).

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "zahir/core/types.hpp"

namespace zahir::io {

class JsonWriter {
public:
    explicit JsonWriter(std::ostream& out) : out_(out) {}

    JsonWriter& begin_object() { return open('{'); }
    JsonWriter& end_object() { return close('}'); }
    JsonWriter& begin_array() { return open('['); }
    JsonWriter& end_array() { return close(']'); }

    JsonWriter& key(std::string_view k) {
        separate();
        string_literal(k);
        out_ << ": ";
        after_key_ = true;
        return *this;
    }

    JsonWriter& value(std::string_view s) {
        separate();
        string_literal(s);
        return *this;
    }
    JsonWriter& value(const char* s) { return value(std::string_view(s)); }
    JsonWriter& value(bool b) {
        separate();
        out_ << (b ? "true" : "false");
        return *this;
    }
    JsonWriter& value(std::size_t n) {
        separate();
        out_ << n;
        return *this;
    }
    JsonWriter& value(int n) {
        separate();
        out_ << n;
        return *this;
    }
    JsonWriter& value(double x) {
        separate();
        number(x);
        return *this;
    }
    JsonWriter& value(float x) { return value(static_cast<double>(x)); }
    /// A vector as a one-line array: [x, y, z].
    JsonWriter& value(const Vec3& v) { return inline_numbers({v.x, v.y, v.z}); }
    JsonWriter& value(const Vec2& v) { return inline_numbers({v.x, v.y}); }

    template <class T>
    JsonWriter& field(std::string_view k, const T& v) {
        return key(k).value(v);
    }

private:
    JsonWriter& inline_numbers(std::initializer_list<float> xs) {
        separate();
        out_ << '[';
        bool first = true;
        for (const float x : xs) {
            if (!first) out_ << ", ";
            first = false;
            number(x);
        }
        out_ << ']';
        return *this;
    }
    void number(double x) {
        if (!std::isfinite(x)) {  // JSON has no NaN or infinity
            out_ << "null";
            return;
        }
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.9g", x);
        out_ << buf;
    }
    JsonWriter& open(char c) {
        separate();
        out_ << c;
        first_.push_back(true);
        return *this;
    }
    JsonWriter& close(char c) {
        const bool empty = first_.back();
        first_.pop_back();
        if (!empty) newline();
        out_ << c;
        if (first_.empty()) out_ << '\n';
        return *this;
    }
    void newline() { out_ << '\n' << std::string(2 * first_.size(), ' '); }
    void separate() {
        if (after_key_) {
            after_key_ = false;
            return;
        }
        if (first_.empty()) return;
        if (!first_.back()) out_ << ',';
        first_.back() = false;
        newline();
    }
    /// The length of the well-formed UTF-8 sequence at s[i] (Unicode 15, table 3-7: no overlong forms, no
    /// surrogates, nothing above U+10FFFF), or 0 when the bytes there are not one.
    static std::size_t utf8_length(std::string_view s, std::size_t i) {
        const auto b = [&](std::size_t k) { return i + k < s.size() ? static_cast<unsigned char>(s[i + k]) : 0u; };
        const auto cont = [&](std::size_t k, unsigned lo = 0x80, unsigned hi = 0xBF) {
            return b(k) >= lo && b(k) <= hi;
        };
        const unsigned c = b(0);
        if (c >= 0xC2 && c <= 0xDF) return cont(1) ? 2 : 0;
        if (c == 0xE0) return cont(1, 0xA0) && cont(2) ? 3 : 0;
        if (c == 0xED) return cont(1, 0x80, 0x9F) && cont(2) ? 3 : 0;
        if (c >= 0xE1 && c <= 0xEF) return cont(1) && cont(2) ? 3 : 0;
        if (c == 0xF0) return cont(1, 0x90) && cont(2) && cont(3) ? 4 : 0;
        if (c >= 0xF1 && c <= 0xF3) return cont(1) && cont(2) && cont(3) ? 4 : 0;
        if (c == 0xF4) return cont(1, 0x80, 0x8F) && cont(2) && cont(3) ? 4 : 0;
        return 0;
    }
    /// A JSON string. Well-formed UTF-8 passes through; each byte that is not part of such a sequence (names in
    /// MD2 and OBJ files are raw bytes, often Latin-1) becomes U+FFFD, so the output is always valid JSON.
    void string_literal(std::string_view s) {
        out_ << '"';
        for (std::size_t i = 0; i < s.size(); ++i) {
            const char ch = s[i];
            const auto c = static_cast<unsigned char>(ch);
            if (c >= 0x80) {
                const std::size_t n = utf8_length(s, i);
                if (n == 0) {
                    out_ << "\\ufffd";
                } else {
                    out_ << s.substr(i, n);
                    i += n - 1;
                }
                continue;
            }
            switch (c) {
                case '"': out_ << "\\\""; break;
                case '\\': out_ << "\\\\"; break;
                case '\n': out_ << "\\n"; break;
                case '\r': out_ << "\\r"; break;
                case '\t': out_ << "\\t"; break;
                default:
                    if (c < 0x20) {
                        char buf[8];
                        std::snprintf(buf, sizeof buf, "\\u%04x", c);
                        out_ << buf;
                    } else {
                        out_ << ch;
                    }
            }
        }
        out_ << '"';
    }

    std::ostream& out_;
    std::vector<bool> first_;
    bool after_key_ = false;
};

}  // namespace zahir::io
