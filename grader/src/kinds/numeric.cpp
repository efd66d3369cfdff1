#include "kinds/numeric.h"

#include "cg/error.h"
#include "cg/json_util.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <utility>

namespace cg::grader {

namespace {

// The shortest decimal that reads back as the same float, so reference files stay
// small and exact.
double tidy(float value) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.9g", static_cast<double>(value));
    return std::strtod(buffer, nullptr);
}

nlohmann::json floats(const float* values, int count) {
    nlohmann::json list = nlohmann::json::array();
    for (int i = 0; i < count; ++i) list.push_back(tidy(values[i]));
    return list;
}

// How far outside its tolerance a value is: <= 1 passes, +inf for NaN or Inf.
double errorRatio(float actual, float expected, const Tolerance& tolerance) {
    if (!std::isfinite(actual)) return std::numeric_limits<double>::infinity();
    const double allowed = tolerance.abs + tolerance.rel * std::fabs(static_cast<double>(expected));
    const double error = std::fabs(static_cast<double>(actual) - static_cast<double>(expected));
    if (allowed <= 0.0) return error == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
    return error / allowed;
}

}  // namespace

bool withinTolerance(float actual, float expected, const Tolerance& tolerance) {
    return errorRatio(actual, expected, tolerance) <= 1.0;
}

namespace {

// Whether `actual` is what `candidate` gives, component by component: within `loose`,
// or non-finite both (a NaN a suspect predicts is evidence too).
bool sameAnswer(const float* actual, const float* candidate, int width, const Tolerance& loose) {
    for (int k = 0; k < width; ++k) {
        const bool finite = std::isfinite(actual[k]), candidateFinite = std::isfinite(candidate[k]);
        if (finite != candidateFinite) return false;
        if (finite && !withinTolerance(actual[k], candidate[k], loose)) return false;
    }
    return true;
}

// The known mistake that explains the wrong answers, or null when the evidence is weak.
// A suspect is judged only where it differs from the right answer (the inputs that can
// tell it apart): there the answers must be its own at nearly every input (90%), it must
// account for nearly all the wrong answers (90%), and every other suspect must explain
// at most half as many. So a mistake that shows at one extreme case, where several
// suspects happen to agree with it, names none of them.
const Suspect* likelyCause(const Probe& probe, const NumericReference& reference, const std::vector<float>& actual,
                           const Tolerance& tolerance, const std::vector<size_t>& wrong) {
    Tolerance loose = tolerance;
    loose.rel = std::max(tolerance.rel * 10.0, 1e-3);
    loose.abs = std::max(tolerance.abs * 10.0, 1e-4);
    const int in = probe.inputWidth(), out = probe.outputWidth;
    std::vector<float> candidate(static_cast<size_t>(out));
    const Suspect* best = nullptr;
    size_t bestMatches = 0, runnerUp = 0;
    for (const Suspect& suspect : probe.suspects) {
        size_t telling = 0, agrees = 0, explained = 0;
        for (size_t i = 0; i < reference.size(); ++i) {
            suspect.candidate(reference.inputs.data() + i * in, candidate.data());
            if (sameAnswer(candidate.data(), reference.expected.data() + i * out, out, loose)) continue;
            ++telling;
            if (sameAnswer(actual.data() + i * out, candidate.data(), out, loose)) ++agrees;
        }
        for (size_t i : wrong) {
            suspect.candidate(reference.inputs.data() + i * in, candidate.data());
            if (sameAnswer(actual.data() + i * out, candidate.data(), out, loose)) ++explained;
        }
        if (telling == 0 || agrees * 10 < telling * 9) explained = 0;
        if (explained > bestMatches) {
            runnerUp = bestMatches;
            bestMatches = explained;
            best = &suspect;
        } else {
            runnerUp = std::max(runnerUp, explained);
        }
    }
    if (!best || bestMatches * 10 < wrong.size() * 9 || runnerUp * 2 > bestMatches) return nullptr;
    return best;
}

}  // namespace

namespace {

// The reference as bless writes it, read in one pass: nlohmann's parse and the checked
// walk of json::Node (a key path string for every number) were nearly all of the 7 ms
// a numeric test cost the parent. The scanner accepts JSON (RFC 8259) of the expected shape only and
// gives up on anything else, non-ASCII text and \u escapes included; the checked path then
// reads the file again and says what is wrong with it, in the words it always did. Its
// numbers are what nlohmann makes of them: integers through a 64-bit integer, the rest
// correctly rounded to double (std::from_chars, as strtod), then each to float.
class ReferenceScanner {
public:
    ReferenceScanner(const char* begin, const char* end, const Probe& probe)
        : p_(begin), end_(end), in_(static_cast<size_t>(probe.inputWidth())),
          out_(static_cast<size_t>(probe.outputWidth)) {}

    bool document(NumericReference& r) {
        bool function = false, cases = false, lobe = false;
        if (!object([&](const std::string& key) {
                if (key == "function") return !std::exchange(function, true) && string(&r.function);
                if (key == "cases") return !std::exchange(cases, true) && list(r.inputs, r.expected, r.labels);
                if (key == "lobe") return !std::exchange(lobe, true) && list(r.lobeInputs, r.lobeExpected, r.lobeLabels);
                return skipValue(0);
            })) {
            return false;
        }
        space();
        return p_ == end_ && function && cases && !r.labels.empty();
    }

private:
    void space() {
        while (p_ != end_ && (*p_ == ' ' || *p_ == '\n' || *p_ == '\r' || *p_ == '\t')) ++p_;
    }
    bool take(char c) {
        space();
        if (p_ == end_ || *p_ != c) return false;
        ++p_;
        return true;
    }
    // An object, each member's value read by `member(key)`.
    template <class Member>
    bool object(Member&& member) {
        if (!take('{')) return false;
        if (take('}')) return true;
        do {
            std::string key;
            space();
            if (!string(&key) || !take(':') || !member(key)) return false;
        } while (take(','));
        return take('}');
    }

    // A string of printable ASCII with the short escapes; `out` may be null.
    bool string(std::string* out) {
        space();
        if (p_ == end_ || *p_ != '"') return false;
        ++p_;
        while (p_ != end_) {
            const unsigned char c = static_cast<unsigned char>(*p_++);
            if (c == '"') return true;
            if (c < 0x20 || c >= 0x80) return false;
            char value = static_cast<char>(c);
            if (c == '\\') {
                if (p_ == end_) return false;
                switch (*p_++) {
                    case '"': value = '"'; break;
                    case '\\': value = '\\'; break;
                    case '/': value = '/'; break;
                    case 'b': value = '\b'; break;
                    case 'f': value = '\f'; break;
                    case 'n': value = '\n'; break;
                    case 'r': value = '\r'; break;
                    case 't': value = '\t'; break;
                    default: return false;  // \u and invalid escapes: the checked path's
                }
            }
            if (out) out->push_back(value);
        }
        return false;
    }

    // A JSON number (RFC 8259 section 6), finite.
    bool number(double* out) {
        space();
        const char* start = p_;
        const char* q = p_;
        if (q != end_ && *q == '-') ++q;
        if (q == end_ || *q < '0' || *q > '9') return false;
        if (*q == '0') {
            ++q;
        } else {
            while (q != end_ && *q >= '0' && *q <= '9') ++q;
        }
        bool integer = true;
        if (q != end_ && *q == '.') {
            integer = false;
            ++q;
            if (q == end_ || *q < '0' || *q > '9') return false;
            while (q != end_ && *q >= '0' && *q <= '9') ++q;
        }
        if (q != end_ && (*q == 'e' || *q == 'E')) {
            integer = false;
            ++q;
            if (q != end_ && (*q == '+' || *q == '-')) ++q;
            if (q == end_ || *q < '0' || *q > '9') return false;
            while (q != end_ && *q >= '0' && *q <= '9') ++q;
        }
        p_ = q;
        double value = 0.0;
        if (integer) {
            // nlohmann keeps an integer that fits 64 bits as one (so "-0" is 0).
            if (*start == '-') {
                std::int64_t i = 0;
                if (std::from_chars(start, q, i).ec == std::errc()) value = static_cast<double>(i);
                else integer = false;
            } else {
                std::uint64_t u = 0;
                if (std::from_chars(start, q, u).ec == std::errc()) value = static_cast<double>(u);
                else integer = false;
            }
        }
        if (!integer) {
            const std::from_chars_result parsed = std::from_chars(start, q, value);
            if (parsed.ec != std::errc() || parsed.ptr != q) return false;
        }
        if (!std::isfinite(value)) return false;
        *out = value;
        return true;
    }

    // An array of exactly `count` numbers, appended to `values` as floats.
    bool numbers(size_t count, std::vector<float>& values) {
        if (!take('[')) return false;
        size_t n = 0;
        if (!take(']')) {
            do {
                double v = 0.0;
                if (++n > count || !number(&v)) return false;
                values.push_back(static_cast<float>(v));
            } while (take(','));
            if (!take(']')) return false;
        }
        return n == count;
    }

    bool list(std::vector<float>& inputs, std::vector<float>& expected, std::vector<std::string>& labels) {
        if (!take('[')) return false;
        if (take(']')) return true;
        do {
            bool in = false, out = false, label = false;
            std::string text;
            if (!object([&](const std::string& key) {
                    if (key == "in") return !std::exchange(in, true) && numbers(in_, inputs);
                    if (key == "out") return !std::exchange(out, true) && numbers(out_, expected);
                    if (key == "label") return !std::exchange(label, true) && string(&text);
                    return skipValue(0);
                }) ||
                !in || !out) {
                return false;
            }
            labels.push_back(std::move(text));
        } while (take(','));
        return take(']');
    }

    bool literal(const char* word) {
        const size_t n = std::strlen(word);
        if (static_cast<size_t>(end_ - p_) < n || std::memcmp(p_, word, n) != 0) return false;
        p_ += n;
        return true;
    }

    bool skipValue(int depth) {
        if (depth > 32) return false;
        space();
        if (p_ == end_) return false;
        switch (*p_) {
            case '"': return string(nullptr);
            case '{': return object([&](const std::string&) { return skipValue(depth + 1); });
            case '[': {
                ++p_;
                if (take(']')) return true;
                do {
                    if (!skipValue(depth + 1)) return false;
                } while (take(','));
                return take(']');
            }
            case 't': return literal("true");
            case 'f': return literal("false");
            case 'n': return literal("null");
            default: {
                double v = 0.0;
                return number(&v);
            }
        }
    }

    const char* p_;
    const char* end_;
    size_t in_, out_;
};

// The file's bytes; false when it cannot be read to its end.
bool readBytes(const std::string& path, std::string& text) {
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
    if (!file) return false;
    char buffer[1 << 16];
    size_t got = 0;
    while ((got = std::fread(buffer, 1, sizeof buffer, file.get())) > 0) text.append(buffer, got);
    return !std::ferror(file.get());
}

}  // namespace

std::optional<NumericReference> scanNumericReference(const std::string& text, const Probe& probe) {
    NumericReference r;
    if (!ReferenceScanner(text.data(), text.data() + text.size(), probe).document(r) || r.function != probe.function) {
        return std::nullopt;
    }
    return r;
}

NumericReference readNumericReference(const std::string& path, const Probe& probe) {
    std::string text;
    if (readBytes(path, text)) {
        if (std::optional<NumericReference> r = scanNumericReference(text, probe)) return std::move(*r);
    }
    return readNumericReferenceChecked(path, probe);
}

NumericReference readNumericReferenceChecked(const std::string& path, const Probe& probe) {
    std::ifstream probeFile(path);
    if (!probeFile) {
        throw Error("no reference " + displayPath(path) + " for " + probe.function +
                    ": course staff make it with `cg-grade bless`");
    }
    probeFile.close();
    const nlohmann::json document = json::parseFile(path);
    const json::Node root(document, path);
    NumericReference reference;
    reference.function = root.get("function").string();
    if (reference.function != probe.function) {
        root.get("function").error("is for " + reference.function + ", not " + probe.function +
                                   "; run `cg-grade bless` again");
    }
    const json::Node cases = root.get("cases");
    for (size_t i = 0; i < cases.size(); ++i) {
        const json::Node c = cases[i];
        const json::Node in = c.get("in"), out = c.get("out");
        if (in.size() != static_cast<size_t>(probe.inputWidth()) || out.size() != static_cast<size_t>(probe.outputWidth)) {
            c.error("has the wrong number of values for " + probe.function + "; run `cg-grade bless` again");
        }
        for (size_t k = 0; k < in.size(); ++k) reference.inputs.push_back(static_cast<float>(in[k].number()));
        for (size_t k = 0; k < out.size(); ++k) reference.expected.push_back(static_cast<float>(out[k].number()));
        reference.labels.push_back(c.string("label", ""));
    }
    if (reference.labels.empty()) root.get("cases").error("is empty; run `cg-grade bless` again");
    if (root.has("lobe")) {
        const json::Node lobe = root.get("lobe");
        for (size_t i = 0; i < lobe.size(); ++i) {
            const json::Node c = lobe[i];
            const json::Node in = c.get("in"), out = c.get("out");
            if (in.size() != static_cast<size_t>(probe.inputWidth()) ||
                out.size() != static_cast<size_t>(probe.outputWidth)) {
                c.error("has the wrong number of values for " + probe.function + "; run `cg-grade bless` again");
            }
            for (size_t k = 0; k < in.size(); ++k) reference.lobeInputs.push_back(static_cast<float>(in[k].number()));
            for (size_t k = 0; k < out.size(); ++k) reference.lobeExpected.push_back(static_cast<float>(out[k].number()));
            reference.lobeLabels.push_back(c.string("label", ""));
        }
    }
    return reference;
}

void writeNumericReference(const std::string& path, const NumericReference& reference, const Probe& probe) {
    // One case a line, so that a change to the references reads well in a diff.
    std::ofstream out(path);
    if (!out) throw Error(path + ": cannot write the reference");
    out << "{\n  \"function\": " << nlohmann::json(reference.function).dump() << ",\n"
        << "  \"made_by\": \"cg-grade bless, from solutions/\",\n  \"cases\": [\n";
    const int in = probe.inputWidth(), outWidth = probe.outputWidth;
    auto writeCases = [&](const std::vector<float>& inputs, const std::vector<float>& expected,
                          const std::vector<std::string>& labels) {
        for (size_t i = 0; i < labels.size(); ++i) {
            nlohmann::json c = {{"in", floats(inputs.data() + i * in, in)},
                                {"out", floats(expected.data() + i * outWidth, outWidth)}};
            if (!labels[i].empty()) c["label"] = labels[i];
            out << "    " << c.dump() << (i + 1 < labels.size() ? ",\n" : "\n");
        }
    };
    writeCases(reference.inputs, reference.expected, reference.labels);
    if (!reference.lobeLabels.empty()) {
        out << "  ],\n  \"lobe\": [\n";
        writeCases(reference.lobeInputs, reference.lobeExpected, reference.lobeLabels);
    }
    out << "  ]\n}\n";
    if (!out) throw Error(path + ": cannot write the reference");
}

std::string describeChange(const NumericReference& before, const NumericReference& after) {
    if (before.inputs != after.inputs || before.labels != after.labels) return "new inputs";
    if (before.lobeInputs != after.lobeInputs || before.lobeExpected != after.lobeExpected) return "a new lobe";
    size_t changed = 0;
    double largest = 0.0;
    for (size_t i = 0; i < after.expected.size() && i < before.expected.size(); ++i) {
        if (tidy(before.expected[i]) != tidy(after.expected[i])) {
            ++changed;
            largest = std::max(largest, std::fabs(static_cast<double>(before.expected[i]) - after.expected[i]));
        }
    }
    if (before.expected.size() != after.expected.size()) return "a different number of values";
    if (changed == 0) return "";
    char line[128];
    std::snprintf(line, sizeof line, "%zu of %zu values changed, by up to %.3g", changed, after.expected.size(),
                  largest);
    return line;
}

void scoreNumeric(const Probe& probe, const NumericReference& reference, const std::vector<float>& actual,
                  const Tolerance& tolerance, bool extreme, TestResult& result) {
    const size_t n = reference.size();
    const int in = probe.inputWidth(), out = probe.outputWidth;
    std::vector<size_t> wrong;
    std::vector<double> ratio(n, 0.0);
    size_t worst = 0, nonFinite = 0;
    for (size_t i = 0; i < n; ++i) {
        bool finite = true;
        for (int k = 0; k < out; ++k) {
            const size_t j = i * out + static_cast<size_t>(k);
            ratio[i] = std::max(ratio[i], errorRatio(actual[j], reference.expected[j], tolerance));
            finite = finite && std::isfinite(actual[j]);
        }
        if (!finite) ++nonFinite;
        if (ratio[i] > 1.0) wrong.push_back(i);
        if (ratio[i] > ratio[worst]) worst = i;
    }
    char text[256];
    result.metrics = {{"inputs", n}, {"wrong", wrong.size()}, {"non_finite", nonFinite},
                      {"worst_error_over_tolerance", std::isfinite(ratio[worst]) ? ratio[worst] : -1.0}};
    if (wrong.empty()) {
        result.status = Status::Passed;
        std::snprintf(text, sizeof text, "all %zu %s within tolerance (worst: %.2g of the allowed error)", n,
                      extreme ? "extreme cases" : "inputs", ratio[worst]);
        result.summary = text;
        return;
    }
    result.status = Status::Failed;
    std::snprintf(text, sizeof text, "wrong at %zu of %zu %s", wrong.size(), n, extreme ? "extreme cases" : "inputs");
    result.summary = text;
    if (nonFinite) result.summary += " (" + std::to_string(nonFinite) + " of them NaN or infinite)";

    auto describeCase = [&](size_t i) {
        std::string s = "input #" + std::to_string(i);
        if (!reference.labels[i].empty()) s += " [" + reference.labels[i] + "]";
        s += ": " + probe.describe(reference.inputs.data() + i * in) + "\n";
        s += "    expected " + probe.describeOutput(reference.expected.data() + i * out) + "\n";
        s += "    got      " + probe.describeOutput(actual.data() + i * out) + "\n";
        return s;
    };
    std::string details = "worst " + describeCase(worst);
    if (extreme) {
        // Every extreme case has a name: list the others that fail too (a few).
        int listed = 0;
        for (size_t i : wrong) {
            if (i == worst) continue;
            if (++listed > 4) {
                details += "... and " + std::to_string(wrong.size() - 5) + " more\n";
                break;
            }
            details += "also " + describeCase(i);
        }
    }
    const Suspect* cause = likelyCause(probe, reference, actual, tolerance, wrong);
    if (cause) {
        details += std::string("likely cause: ") + cause->hint + "\n";
        result.metrics["likely_cause"] = cause->hint;
    } else if (nonFinite) {
        details += "NaN or Inf: guard the degenerate case (a zero-length vector, a division by zero, "
                   "pow or sqrt of a negative number)\n";
    }
    result.details = details;
}

}  // namespace cg::grader
