// CI's replay of the fuzz corpus: every file of presets/, tests/data/bad/ and
// tests/fuzz/corpus/ (plus the generated big cases) goes through the libFuzzer harness
// function, built here with the normal compiler, and every invariant must hold.
#include <QtTest>

#include "../fuzz/harness.h"
#include "corpus.h"

using namespace pyro::reliability;

class CorpusReplayTest : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void everyCorpusFileKeepsTheHarnessInvariants() {
        std::vector<fs::path> files = presetFiles();
        for (const auto& dir : {badDir(), sourceDir() / "tests" / "fuzz" / "corpus"})
            for (const auto& p : filesUnder(dir)) files.push_back(p);
        // Generated cases up to 1 MB (the deep nestings); the bigger ones are the loaders' tests.
        std::error_code ec;
        for (const BadCase& c : badCases())
            if (!c.generate.empty() && fs::is_regular_file(c.path, ec) && fs::file_size(c.path, ec) < (1u << 20))
                files.push_back(c.path);
        QVERIFY(files.size() >= 30);
        int counts[4] = {0, 0, 0, 0};
        for (const auto& p : files) {
            const std::string text = readFile(p);
            const pyro::fuzz::RunResult r =
                pyro::fuzz::runOne(reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
            QVERIFY2(r.violation.empty(), (p.string() + ": " + r.violation).c_str());
            counts[int(r.outcome)]++;
        }
        qInfo("%zu files: %d refused at load, %d refused by validation, %d simulated, %d skipped",
              files.size(), counts[0], counts[1], counts[2], counts[3]);
        if (!presetFiles().empty()) QVERIFY2(counts[int(pyro::fuzz::Outcome::Simulated)] > 0, "nothing simulated");
    }
};

QTEST_GUILESS_MAIN(CorpusReplayTest)
#include "corpus_replay_test.moc"
