// Helpers for the CLI tests: run the built pyrograph-cli, list the shipped presets.
#pragma once

#include <QDir>
#include <QProcess>
#include <QString>
#include <QStringList>
#include <QTemporaryDir>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace clitest {

struct Run {
    bool started = false;
    bool finished = false;
    bool crashed = false;
    int exitCode = -1;
    std::string out, err;
    std::string describe() const {
        return "exit " + std::to_string(exitCode) + (crashed ? " (crashed)" : "") + (finished ? "" : " (did not finish)") +
               "\nstdout: " + out.substr(0, 800) + "\nstderr: " + err.substr(0, 800);
    }
    bool ok() const { return finished && !crashed && exitCode == 0; }
};

inline QString cliPath() { return QStringLiteral(PYROGRAPH_CLI_PATH); }

// Runs the CLI to completion (or kills it after limitMs: a hang, never a timing measurement).
inline Run runCli(const QStringList& args, int limitMs = 300000) {
    QProcess p;
    p.start(cliPath(), args);
    Run r;
    r.started = p.waitForStarted(30000);
    if (!r.started) {
        r.err = "could not start " + cliPath().toStdString();
        return r;
    }
    r.finished = p.waitForFinished(limitMs);
    if (!r.finished) {
        p.kill();
        p.waitForFinished(10000);
    }
    r.crashed = p.exitStatus() == QProcess::CrashExit;
    r.exitCode = p.exitCode();
    r.out = p.readAllStandardOutput().toStdString();
    r.err = p.readAllStandardError().toStdString();
    return r;
}

inline std::filesystem::path sourceDir() { return PYROGRAPH_SOURCE_DIR; }

inline std::vector<std::filesystem::path> shippedPresets() {
    std::vector<std::filesystem::path> files;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(sourceDir() / "presets", ec))
        if (e.path().extension() == ".json") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    return files;
}

inline QString q(const std::filesystem::path& p) { return QString::fromStdString(p.string()); }

inline std::string readAll(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

inline void writeAll(const std::filesystem::path& p, const std::string& text) {
    std::ofstream out(p, std::ios::binary);
    out << text;
}

}  // namespace clitest
