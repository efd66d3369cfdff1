#include "worker/protocol.h"

#include "common/text.h"

#include <cstddef>
#include <cstdlib>
#include <string_view>

namespace cg::grader {

std::string encodeResponse(const nlohmann::json& header, const std::string& payload) {
    nlohmann::json h = header;
    h["payload_bytes"] = payload.size();
    // An exception's message is whatever bytes the submission threw: sent as valid UTF-8
    // rather than stopping the worker.
    return h.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n" + payload;
}

namespace {

// Every string of an answer cut to kMaxAnswerStringBytes (text.h) as it is decoded: an
// exception's message of 20 MiB must not become 20 MiB in every report, nor in the
// grader's memory many times over.
void capStrings(nlohmann::json& value) {
    if (value.is_string()) {
        std::string& text = value.get_ref<std::string&>();
        if (text.size() > kMaxAnswerStringBytes) text = capText(text, kMaxAnswerStringBytes);
    } else if (value.is_array() || value.is_object()) {
        for (nlohmann::json& item : value) capStrings(item);
    }
}

}  // namespace

Response decodeResponse(const std::string& bytes) {
    Response r;
    // The stop marker, if a handler wrote one: "CG-WORKER-STOPPED signal=11 batch=0 index=17 [overflow=1] stage=evaluating\n".
    const std::string marker = kCrashMarker;
    const size_t at = bytes.rfind(marker);
    // The answer without the marker, read in place (it may be hundreds of MB).
    std::string_view body = bytes;
    if (at != std::string::npos) {
        r.stopped = true;
        const std::string line = bytes.substr(at + marker.size(), bytes.find('\n', at + marker.size()) - at - marker.size());
        auto field = [&](const char* name) -> std::string {
            const std::string key = std::string(name) + "=";
            const size_t p = line.find(key);
            if (p == std::string::npos) return "";
            const size_t end = line.find(' ', p);
            return line.substr(p + key.size(), end == std::string::npos ? std::string::npos : end - p - key.size());
        };
        r.stopSignal = std::atoi(field("signal").c_str());
        const std::string batch = field("batch");
        r.stopBatch = batch.empty() ? -1 : std::atol(batch.c_str());
        const std::string index = field("index");
        r.stopIndex = index.empty() ? -1 : std::atol(index.c_str());
        r.stopStage = field("stage");
        r.stackOverflow = field("overflow") == "1";
        body = body.substr(0, at);
    }
    const size_t newline = body.find('\n');
    if (newline == std::string::npos) {
        r.problem = body.empty() ? "the test ended without a result" : "the result is cut short";
        return r;
    }
    try {
        r.header = nlohmann::json::parse(body.begin(), body.begin() + static_cast<std::ptrdiff_t>(newline));
    } catch (const nlohmann::json::exception&) {
        r.tampered = true;
        r.problem = "the result is malformed (did the submission write to file descriptor 3?)";
        return r;
    }
    if (!r.header.is_object() || !r.header.contains("payload_bytes") || !r.header["payload_bytes"].is_number_unsigned()) {
        r.tampered = true;
        r.problem = "the result is malformed (did the submission write to file descriptor 3?)";
        return r;
    }
    capStrings(r.header);
    const size_t size = r.header["payload_bytes"].get<size_t>();
    const std::string_view payload = body.substr(newline + 1);
    r.payload = payload;
    if (payload.size() > size) {
        // Only the worker's own message belongs on fd 3; anything more was written by the
        // submission, before or after it.
        r.tampered = true;
        r.problem = "the result carries " + std::to_string(payload.size() - size) +
                    " bytes more than it declares (did the submission write to file descriptor 3?)";
        return r;
    }
    if (payload.size() != size) {
        r.problem = "the result is cut short (" + std::to_string(payload.size()) + " of " + std::to_string(size) +
                    " bytes)";
        return r;
    }
    r.complete = true;
    return r;
}

}  // namespace cg::grader
