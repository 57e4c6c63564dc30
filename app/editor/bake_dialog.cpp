#include "bake_dialog.h"

#include <QCheckBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QEventLoop>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QMessageBox>
#include <QProgressDialog>
#include <QPushButton>
#include <QSpinBox>
#include <QStandardPaths>
#include <QThread>
#include <QTimer>
#include <atomic>
#include <mutex>

#include "pyrograph/bake/vdb_bake.h"

namespace pyro::editor {

namespace {
QString framesText(const std::vector<int>& frames) {
    if (frames.empty()) return QObject::tr("none");
    // Runs like "1-12, 14".
    QStringList parts;
    std::size_t i = 0;
    while (i < frames.size()) {
        std::size_t j = i;
        while (j + 1 < frames.size() && frames[j + 1] == frames[j] + 1) ++j;
        parts << (i == j ? QString::number(frames[i]) : QStringLiteral("%1-%2").arg(frames[i]).arg(frames[j]));
        i = j + 1;
    }
    return parts.join(", ");
}
}  // namespace

void runBakeDialog(const nodes::CompiledScene& scene, const QString& name, QWidget* parent) {
    QDialog dlg(parent);
    dlg.setObjectName("bakeDialog");
    dlg.setWindowTitle(QObject::tr("Bake VDB"));
    auto* form = new QFormLayout(&dlg);
    auto* dirEdit = new QLineEdit(QDir(QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation))
                                      .filePath("pyrograph-bake/" + (name.isEmpty() ? QStringLiteral("bake") : name)));
    dirEdit->setObjectName("bakeFolder");
    auto* browse = new QPushButton(QObject::tr("Browse…"));
    auto* dirRow = new QHBoxLayout;
    dirRow->addWidget(dirEdit, 1);
    dirRow->addWidget(browse);
    form->addRow(QObject::tr("Folder"), dirRow);
    QObject::connect(browse, &QPushButton::clicked, &dlg, [&] {
        const QString d = QFileDialog::getExistingDirectory(&dlg, QObject::tr("Bake folder"), dirEdit->text());
        if (!d.isEmpty()) dirEdit->setText(d);
    });
    auto* first = new QSpinBox;
    first->setObjectName("bakeFirstFrame");
    first->setRange(0, 100000);
    first->setValue(scene.output.bakeStart);
    auto* last = new QSpinBox;
    last->setObjectName("bakeLastFrame");
    last->setRange(0, 100000);
    last->setValue(scene.output.bakeEnd);
    form->addRow(QObject::tr("First frame"), first);
    form->addRow(QObject::tr("Last frame"), last);
    const bake::BakeSettings defaults = bake::settingsFrom(scene.output);
    auto* voxel = new QDoubleSpinBox;
    voxel->setObjectName("bakeVoxelSize");
    voxel->setDecimals(4);
    voxel->setRange(0.001, 10.0);
    voxel->setSingleStep(0.005);
    voxel->setSuffix(" m");
    voxel->setValue(defaults.voxelSize);
    form->addRow(QObject::tr("Voxel size"), voxel);
    auto* half = new QCheckBox(QObject::tr("16-bit half floats"));
    half->setChecked(defaults.halfPrecision);
    auto* compress = new QCheckBox(QObject::tr("Compress"));
    compress->setChecked(defaults.compress);
    form->addRow(QString(), half);
    form->addRow(QString(), compress);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
    buttons->setObjectName("bakeButtons");
    buttons->button(QDialogButtonBox::Ok)->setText(QObject::tr("Bake"));
    form->addRow(buttons);
    QObject::connect(buttons, &QDialogButtonBox::accepted, &dlg, &QDialog::accept);
    QObject::connect(buttons, &QDialogButtonBox::rejected, &dlg, &QDialog::reject);
    if (dlg.exec() != QDialog::Accepted) return;
    if (last->value() < first->value()) {
        QMessageBox::warning(parent, QObject::tr("Bake VDB"), QObject::tr("The last frame is before the first."));
        return;
    }
    if (dirEdit->text().trimmed().isEmpty()) {
        QMessageBox::warning(parent, QObject::tr("Bake VDB"), QObject::tr("Choose a folder to bake into."));
        return;
    }

    bake::BakeSettings settings = defaults;
    settings.voxelSize = float(voxel->value());
    settings.halfPrecision = half->isChecked();
    settings.compress = compress->isChecked();
    const std::filesystem::path dir(QDir::cleanPath(dirEdit->text().trimmed()).toStdString());
    const int f0 = first->value(), f1 = last->value();

    // Shared between the worker and the GUI; the GUI polls it.
    std::mutex m;
    bake::BakeProgress progress;
    std::atomic<bool> cancel{false};
    bake::BakeResult result;
    QString error;

    QThread* worker = QThread::create([&] {
        try {
            result = bake::bakeScene(scene, f0, f1, dir, settings, [&](const bake::BakeProgress& p) {
                {
                    std::lock_guard<std::mutex> lock(m);
                    progress = p;
                }
                return !cancel.load();
            });
        } catch (const std::exception& e) {
            std::lock_guard<std::mutex> lock(m);
            error = QString::fromStdString(e.what());
        }
    });

    QProgressDialog pd(QObject::tr("Baking…"), QString(), 0, 1000, parent);
    pd.setObjectName("bakeProgress");
    pd.setWindowTitle(QObject::tr("Bake VDB"));
    pd.setWindowModality(Qt::WindowModal);
    pd.setMinimumDuration(0);
    pd.setAutoClose(false);
    pd.setAutoReset(false);
    auto* cancelButton = new QPushButton(QObject::tr("Cancel"));
    cancelButton->setObjectName("bakeCancel");
    pd.setCancelButton(cancelButton);
    // QProgressDialog's own cancel() would hide the dialog (and reset it) while the current
    // frame is still being written; keep it up, saying so, until the worker has stopped.
    QObject::disconnect(&pd, SIGNAL(canceled()), &pd, SLOT(cancel()));
    QObject::connect(&pd, &QProgressDialog::canceled, [&] {
        if (cancel.exchange(true)) return;
        cancelButton->setEnabled(false);
        pd.setLabelText(QObject::tr("Cancelling after the current frame…"));
    });
    QTimer poll;
    QObject::connect(&poll, &QTimer::timeout, [&] {
        bake::BakeProgress p;
        {
            std::lock_guard<std::mutex> lock(m);
            p = progress;
        }
        pd.setValue(int(p.fraction * 1000));
        if (cancel) return;
        if (p.frame < f0)
            pd.setLabelText(QObject::tr("Simulating frame %1 (baking starts at frame %2)").arg(p.frame).arg(f0));
        else if (p.framesWritten == 0)
            pd.setLabelText(QObject::tr("Frame %1 of %2–%3, %4 of %5 written")
                                .arg(p.frame).arg(f0).arg(f1).arg(p.framesWritten).arg(f1 - f0 + 1));
        else
            pd.setLabelText(QObject::tr("Frame %1 of %2–%3, %4 of %5 written\n%6 on disk, about %7 in all")
                                .arg(p.frame).arg(f0).arg(f1).arg(p.framesWritten).arg(f1 - f0 + 1)
                                .arg(QString::fromStdString(bake::byteSize(p.bytesWritten)),
                                     QString::fromStdString(bake::byteSize(p.projectedBytes))));
    });
    QEventLoop loop;
    QObject::connect(worker, &QThread::finished, &loop, &QEventLoop::quit);
    poll.start(100);
    worker->start();
    loop.exec();
    worker->wait();
    delete worker;
    poll.stop();
    pd.close();

    // The outcome, in a box the user (or a test) reads: which frames are whole files on disk.
    QMessageBox box(parent);
    box.setObjectName("bakeResult");
    const QString where = QString::fromStdString(dir.string());
    if (!error.isEmpty()) {
        box.setIcon(QMessageBox::Critical);
        box.setWindowTitle(QObject::tr("Bake failed"));
        box.setText(QObject::tr("%1\n\nWhole frames written before the failure are kept; no partial frame "
                                "has a final file name.").arg(error));
    } else if (result.cancelled) {
        box.setIcon(QMessageBox::Information);
        box.setWindowTitle(QObject::tr("Bake cancelled"));
        box.setText(QObject::tr("Cancelled. Whole frames in %1: %2.").arg(where, framesText(result.frames)));
        box.setInformativeText(QObject::tr("Every file with a final name is a complete frame; a frame still "
                                           "being written when you cancelled was discarded."));
    } else {
        box.setIcon(QMessageBox::Information);
        box.setWindowTitle(QObject::tr("Bake finished"));
        box.setText(QObject::tr("Wrote %1 frame(s) (%2), %3, to %4.")
                        .arg(result.frames.size())
                        .arg(framesText(result.frames), QString::fromStdString(bake::byteSize(result.bytesWritten)), where));
        if (result.staleTemporariesRemoved > 0)
            box.setInformativeText(QObject::tr("Removed %1 temporary file(s) that an interrupted bake had left there.")
                                       .arg(result.staleTemporariesRemoved));
    }
    box.exec();
}

}  // namespace pyro::editor
