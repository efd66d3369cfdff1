#include "common/text.h"

#include <algorithm>

namespace cg::grader {

namespace {

constexpr uint32_t kReplacement = 0xFFFD;

// One piece of cleaned text: the bytes as they were when valid, else U+FFFD.
void appendChar(std::string& out, std::string_view text, size_t at, const Utf8Char& c) {
    if (c.valid) {
        out.append(text.data() + at, c.length);
    } else {
        appendUtf8(out, kReplacement);
    }
}

void appendHex(std::string& out, uint32_t code, int digits) {
    static const char* hex = "0123456789ABCDEF";
    for (int shift = 4 * (digits - 1); shift >= 0; shift -= 4) out += hex[(code >> shift) & 0xF];
}

// Characters a terminal acts on rather than shows: C0 and C1 controls, DEL, and those that
// reorder or break what follows (bidirectional overrides, line and paragraph separators).
bool actsOnTerminal(uint32_t code) {
    return code < 0x20 || (code >= 0x7F && code <= 0x9F) || code == 0x061C || code == 0x200E || code == 0x200F ||
           (code >= 0x2028 && code <= 0x202E) || (code >= 0x2066 && code <= 0x2069);
}

// A text capped before ends with its note: the bytes it counts are left out too.
std::string_view withoutNote(std::string_view text, size_t& moreBytes) {
    static constexpr std::string_view kStart = "\n[... ", kEnd = " more bytes not shown]";
    if (text.size() < kStart.size() + kEnd.size() || text.substr(text.size() - kEnd.size()) != kEnd) return text;
    const size_t start = text.rfind(kStart);
    if (start == std::string_view::npos) return text;
    const std::string_view digits = text.substr(start + kStart.size(), text.size() - kEnd.size() - start - kStart.size());
    if (digits.empty() || digits.size() > 19) return text;
    size_t n = 0;
    for (char d : digits) {
        if (d < '0' || d > '9') return text;
        n = n * 10 + static_cast<size_t>(d - '0');
    }
    moreBytes += n;
    return text.substr(0, start);
}

}  // namespace

Utf8Char decodeUtf8(std::string_view text, size_t at) {
    const unsigned char c = static_cast<unsigned char>(text[at]);
    if (c < 0x80) return {c, 1, true};
    // The length the lead byte announces, and the range its second byte must lie in
    // (Unicode's table of well-formed sequences: this rules out overlong forms,
    // surrogates and code points above U+10FFFF).
    size_t length;
    unsigned char low = 0x80, high = 0xBF;
    uint32_t code;
    if (c >= 0xC2 && c <= 0xDF) {
        length = 2, code = c & 0x1Fu;
    } else if (c >= 0xE0 && c <= 0xEF) {
        length = 3, code = c & 0x0Fu;
        if (c == 0xE0) low = 0xA0;
        if (c == 0xED) high = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
        length = 4, code = c & 0x07u;
        if (c == 0xF0) low = 0x90;
        if (c == 0xF4) high = 0x8F;
    } else {
        return {kReplacement, 1, false};  // a continuation byte, C0, C1, F5-FF
    }
    for (size_t k = 1; k < length; ++k) {
        if (at + k >= text.size()) return {kReplacement, k, false};
        const unsigned char b = static_cast<unsigned char>(text[at + k]);
        if (b < low || b > high) return {kReplacement, k, false};
        low = 0x80, high = 0xBF;
        code = (code << 6) | (b & 0x3Fu);
    }
    return {code, length, true};
}

void appendUtf8(std::string& out, uint32_t code) {
    if (code < 0x80) {
        out += static_cast<char>(code);
    } else if (code < 0x800) {
        out += static_cast<char>(0xC0 | (code >> 6));
        out += static_cast<char>(0x80 | (code & 0x3F));
    } else if (code < 0x10000) {
        out += static_cast<char>(0xE0 | (code >> 12));
        out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
        out += static_cast<char>(0x80 | (code & 0x3F));
    } else {
        out += static_cast<char>(0xF0 | (code >> 18));
        out += static_cast<char>(0x80 | ((code >> 12) & 0x3F));
        out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
        out += static_cast<char>(0x80 | (code & 0x3F));
    }
}

std::string validUtf8(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (size_t at = 0; at < text.size();) {
        const Utf8Char c = decodeUtf8(text, at);
        appendChar(out, text, at, c);
        at += c.length;
    }
    return out;
}

std::string capText(std::string_view text, size_t limit, size_t moreBytes) {
    text = withoutNote(text, moreBytes);
    // A text nothing was cut from may run over by a note's length (so that capping a
    // capped text changes nothing); one cut before ends at the limit.
    const size_t keep = moreBytes == 0 ? limit + kCapNoteBytes : limit;
    std::string out;
    out.reserve(std::min(text.size(), keep) + 8);
    size_t cutIn = std::string_view::npos, cutOut = 0;
    size_t at = 0;
    while (at < text.size()) {
        const Utf8Char c = decodeUtf8(text, at);
        const size_t before = out.size();
        appendChar(out, text, at, c);
        if (out.size() > limit && cutIn == std::string_view::npos) {
            cutIn = at;
            cutOut = before;
        }
        at += c.length;
        if (out.size() > keep) break;  // it will be cut: what follows is never shown
    }
    if (out.size() <= keep && at >= text.size()) {
        return moreBytes == 0 ? out : out + "\n[... " + std::to_string(moreBytes) + " more bytes not shown]";
    }
    out.resize(cutOut);
    return out + "\n[... " + std::to_string(text.size() - cutIn + moreBytes) + " more bytes not shown]";
}

std::string terminalText(std::string_view text, bool oneLine, std::string_view indent) {
    std::string out;
    out.reserve(text.size());
    for (size_t at = 0; at < text.size();) {
        const Utf8Char c = decodeUtf8(text, at);
        if (c.code == '\n') {
            if (oneLine) {
                out += "\\n";
            } else {
                out += '\n';
                out.append(indent);
            }
        } else if (c.code == '\t') {
            out += '\t';
        } else if (c.code == '\r') {
            out += "\\r";
        } else if (c.valid && actsOnTerminal(c.code)) {
            if (c.code < 0x100) {
                out += "\\x";
                appendHex(out, c.code, 2);
            } else {
                out += "\\u";
                appendHex(out, c.code, 4);
            }
        } else {
            appendChar(out, text, at, c);
        }
        at += c.length;
    }
    return out;
}

namespace {

// How one markup language writes text: the five characters that are markup become
// entities (the apostrophe's differs), tab, newline and return are written as these
// strings, and the characters it forbids as U+FFFD.
struct MarkupRules {
    const char* apostrophe;
    const char *tab, *newline, *carriageReturn;
    bool (*forbidden)(uint32_t code);  // asked of every other character
};

std::string markupText(std::string_view text, const MarkupRules& rules) {
    std::string out;
    out.reserve(text.size() + text.size() / 8);
    for (size_t at = 0; at < text.size();) {
        const Utf8Char c = decodeUtf8(text, at);
        switch (c.code) {
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '&': out += "&amp;"; break;
            case '"': out += "&quot;"; break;
            case '\'': out += rules.apostrophe; break;
            case '\t': out += rules.tab; break;
            case '\n': out += rules.newline; break;
            case '\r': out += rules.carriageReturn; break;
            default:
                if (rules.forbidden(c.code)) {
                    appendUtf8(out, kReplacement);
                } else {
                    appendChar(out, text, at, c);
                }
        }
        at += c.length;
    }
    return out;
}

// XML 1.0's Char production: no other C0 control, no U+FFFE or U+FFFF.
bool forbiddenInXml(uint32_t code) { return code < 0x20 || code == 0xFFFE || code == 0xFFFF; }

// Controls and noncharacters are parse errors in HTML.
bool forbiddenInHtml(uint32_t code) {
    return code < 0x20 || (code >= 0x7F && code <= 0x9F) || code == 0xFFFE || code == 0xFFFF;
}

}  // namespace

std::string xmlText(std::string_view text, bool attribute) {
    // In an attribute, whitespace as character references: they survive the
    // attribute-value normalisation of XML parsers.
    static constexpr MarkupRules content = {"&apos;", "\t", "\n", "\r", forbiddenInXml};
    static constexpr MarkupRules inAttribute = {"&apos;", "&#9;", "&#10;", "&#13;", forbiddenInXml};
    return markupText(text, attribute ? inAttribute : content);
}

std::string htmlEscape(const std::string& text) {
    // A return is dropped, so that a CRLF line ends once.
    static constexpr MarkupRules html = {"&#39;", "\t", "\n", "", forbiddenInHtml};
    return markupText(text, html);
}

std::string firstLine(const std::string& text, size_t limit) {
    const std::string line = validUtf8(std::string_view(text).substr(0, text.find('\n')));
    if (line.size() <= limit) return line;
    size_t cut = limit;
    while (cut > 0 && (static_cast<unsigned char>(line[cut]) & 0xC0) == 0x80) --cut;
    return line.substr(0, cut) + "\xE2\x80\xA6";  // U+2026, the ellipsis
}

std::string safeFileName(const std::string& name) {
    std::string out = name;
    for (char& c : out) {
        const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                           c == '-' || c == '_';
        if (!plain) c = '_';
    }
    return out;
}

std::string base64Encode(const std::string& bytes) {
    static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    auto byte = [&](size_t at) { return static_cast<uint32_t>(static_cast<unsigned char>(bytes[at])); };
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const uint32_t v = (byte(i) << 16) | (byte(i + 1) << 8) | byte(i + 2);
        out += alphabet[(v >> 18) & 63];
        out += alphabet[(v >> 12) & 63];
        out += alphabet[(v >> 6) & 63];
        out += alphabet[v & 63];
    }
    if (i < bytes.size()) {
        // One or two bytes left: their six-bit groups, then '=' for each missing byte.
        uint32_t v = byte(i) << 16;
        if (i + 1 < bytes.size()) v |= byte(i + 1) << 8;
        out += alphabet[(v >> 18) & 63];
        out += alphabet[(v >> 12) & 63];
        out += i + 1 < bytes.size() ? alphabet[(v >> 6) & 63] : '=';
        out += '=';
    }
    return out;
}

}  // namespace cg::grader
