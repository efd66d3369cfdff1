#pragma once
// Text that comes from a submission (what it printed, an exception's message, a shader
// log, the text of a CG_TODO), made safe for each place a report shows it. A submission
// may print any bytes at all: every report must still be written, valid and of a bounded
// size, and nothing it prints may act on the reader's terminal or forge a line of the
// grader's own.
//
// One decoder serves every output: strict UTF-8 (RFC 3629), so that results.json,
// junit.xml, index.html and the terminal agree on what a byte sequence means. Every
// escaping and safe-name rule of the grader is here, once.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace cg::grader {

// How much of one string from a submission a report shows, in bytes (then a note of how
// much more there was). With 100 tests, the reports stay a few MB whatever is printed.
inline constexpr size_t kMaxSummaryBytes = 2 * 1024;   // a one-line summary
inline constexpr size_t kMaxDetailBytes = 16 * 1024;   // details: a shader log, the open CG_TODOs
inline constexpr size_t kMaxOutputBytes = 16 * 1024;   // what the submission printed
// Any one string of a worker's answer (an exception's message, a shader log), capped as
// the answer is decoded, so that the grader's memory stays bounded too.
inline constexpr size_t kMaxAnswerStringBytes = 16 * 1024;
// The room a note "\n[... N more bytes not shown]" takes: a text at most this much over its
// cap is left whole, so that capping a capped text again changes nothing.
inline constexpr size_t kCapNoteBytes = 48;

// One character of UTF-8 text: its code point and its length in bytes. An ill-formed
// sequence (a stray continuation byte, an overlong form, a surrogate, above U+10FFFF,
// cut short, a byte F5-FF) is `valid = false`, code U+FFFD, and spans its maximal
// subpart (Unicode's recommended practice, as Python's errors="replace" decodes).
struct Utf8Char {
    uint32_t code;
    size_t length;
    bool valid;
};
Utf8Char decodeUtf8(std::string_view text, size_t at);

// Appends code point `code` (at most U+10FFFF) as UTF-8.
void appendUtf8(std::string& out, uint32_t code);

// Valid UTF-8 text comes through byte for byte; each ill-formed sequence becomes U+FFFD.
std::string validUtf8(std::string_view text);

// validUtf8, cut to at most `limit` bytes where a character starts, with a note
// "\n[... N more bytes not shown]": N counts the bytes of `text` left out, plus
// `moreBytes` (left out before it got here), plus those of a note `text` ends with (a
// text capped before). A text nothing was cut from is left whole up to kCapNoteBytes
// over the limit, so that capping a capped text again changes nothing.
std::string capText(std::string_view text, size_t limit, size_t moreBytes = 0);

// For a terminal: valid UTF-8, and no character that a terminal acts on. C0 and C1
// controls (ESC, CR, BEL, backspace, ...), DEL and the bidirectional overrides are written
// as visible escapes (\x1B, \r, \u202E); tab stays. A newline is written as \n in
// `oneLine` mode; otherwise it stays, and every following line starts with `indent`, so
// that no line of the submission's starts where the grader's own lines start.
std::string terminalText(std::string_view text, bool oneLine, std::string_view indent = "");

// For XML 1.0 element content or (`attribute`) a quoted attribute value: valid UTF-8,
// & < > " ' as entities, and the characters XML 1.0 forbids (C0 controls but tab, newline
// and return; U+FFFE, U+FFFF) as U+FFFD. In an attribute, tab, newline and return are
// character references, which survive the attribute-value normalisation of XML parsers.
std::string xmlText(std::string_view text, bool attribute = false);

// For HTML element content and quoted attribute values: valid UTF-8, & < > " ' as
// entities, and the characters HTML calls parse errors (C0 controls but tab and newline,
// C1 controls, DEL, U+FFFE, U+FFFF) as U+FFFD; a return is dropped, so that a CRLF line
// ends once.
std::string htmlEscape(const std::string& text);

// The first line of `text` as valid UTF-8; longer than `limit` bytes, it is cut where a
// character starts and ends in an ellipsis (a table cell's "why").
std::string firstLine(const std::string& text, size_t limit);

// A name (a test id, a task tag) as a file name in the report folder and as an HTML
// fragment: letters, digits, '.', '-' and '_' stay (rubric ids only have those), every
// other byte becomes '_'. ASCII by design, whatever the locale.
std::string safeFileName(const std::string& name);

// RFC 4648 base64, with padding (the HTML report's embedded images).
std::string base64Encode(const std::string& bytes);

}  // namespace cg::grader
