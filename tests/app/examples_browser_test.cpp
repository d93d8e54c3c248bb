// The examples browser (issue 14 item 7) as the user sees it: it opens at once with a tile per
// model (thumbnails still being drawn in the background), the thumbnails arrive rendered
// offscreen (a red sphere's tile has red pixels; a model without _3D gets a card, a broken one
// a card too), they are cached on disk and served from there the next time (a changed model is
// drawn again), and a double-click opens the model.
#include <QListWidget>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QtTest>

#include "app/ide/examples_browser.h"
#include "tests/app/app_test_support.h"

using namespace acumen::ide;
using namespace acumen::ide::testing;

namespace {

bool writeFile(const QString& path, const QByteArray& text) {
  QFile f(path);
  return f.open(QIODevice::WriteOnly) && f.write(text) == text.size();
}

QByteArray sphere(const char* colour) {
  return QByteArray(
             "// One sphere.\nclass Main(simulator)\n  private _3D := [] end\n"
             "  _3D = [[\"Sphere\", [0, 0, 0], 0.6, ") +
         colour + "]];\n  simulator.endTime := 0.1\nend\n";
}

// Pixels close to the colour (r, g, b).
int pixelsNear(const QImage& img, int r, int g, int b) {
  int n = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      QColor c = img.pixelColor(x, y);
      if (std::abs(c.red() - r) + std::abs(c.green() - g) + std::abs(c.blue() - b) < 120) ++n;
    }
  return n;
}

}  // namespace

class ExamplesBrowserTest : public QObject {
  Q_OBJECT
 private slots:
  void thumbnailsAreRenderedInTheBackgroundAndCached();
  void theExamplesOfBothDialectsAreShownSideBySide();
};

void ExamplesBrowserTest::thumbnailsAreRenderedInTheBackgroundAndCached() {
  QTemporaryDir models, cache;
  QVERIFY(
      writeFile(models.filePath(QStringLiteral("red_sphere.acm")), sphere("[1, 0, 0], [0, 0, 0]")));
  QVERIFY(QFile::copy(example("bouncing_ball.acm"), models.filePath("bouncing_ball.acm")));
  QVERIFY(QFile::copy(example("example_1bb.acm"), models.filePath("example_1bb.acm")));
  QVERIFY(
      writeFile(models.filePath(QStringLiteral("broken.acm")),
                "class Main(simulator)\n  private _3D := [] end\n  _3D = [[\"Sphere\",\nend\n"));
  {
    ExamplesBrowser b(models.path(), nullptr, cache.path());
    b.show();
    // Open at once: a tile per model, none drawn yet, all four queued for the background.
    QCOMPARE(b.list()->count(), 4);
    for (const char* f : {"red_sphere.acm", "bouncing_ball.acm", "example_1bb.acm", "broken.acm"})
      QVERIFY2(b.item(QString::fromLatin1(f)) && !b.hasThumbnail(QString::fromLatin1(f)), f);
    QCOMPARE(b.renderer()->pending(), 4);
    QVERIFY(b.item(QStringLiteral("red_sphere.acm"))
                ->toolTip()
                .contains(QStringLiteral("One sphere.")));

    QTRY_VERIFY_WITH_TIMEOUT(b.renderer()->pending() == 0, 120000);
    QImage red = b.thumbnail(QStringLiteral("red_sphere.acm"));
    QCOMPARE(red.size(), ThumbnailRenderer::kSize);
    QVERIFY2(pixelsNear(red, 230, 20, 20) > 400, "the sphere is not drawn");
    QImage ball = b.thumbnail(QStringLiteral("bouncing_ball.acm"));
    QCOMPARE(ball.size(), ThumbnailRenderer::kSize);
    // A model without _3D, and one with a syntax error: cards, not empty scenes.
    QImage card = b.thumbnail(QStringLiteral("example_1bb.acm"));
    QCOMPARE(card.pixelColor(5, 5), QColor(236, 240, 246));
    QImage broken = b.thumbnail(QStringLiteral("broken.acm"));
    QCOMPARE(broken.pixelColor(5, 5), QColor(236, 240, 246));
    QVERIFY(b.item(QStringLiteral("broken.acm")));
    QCOMPARE(b.renderer()->rendered(), 4);
    QCOMPARE(QDir(cache.path()).entryList({QStringLiteral("*.png")}, QDir::Files).size(), 4);
    QTest::qWait(50);
    saveShot(&b, QStringLiteral("examples_browser"));

    // Double-click opens.
    QSignalSpy chosen(&b, &ExamplesBrowser::exampleChosen);
    QListWidgetItem* it = b.item(QStringLiteral("bouncing_ball.acm"));
    QRect r = b.list()->visualItemRect(it);
    QTest::mouseClick(b.list()->viewport(), Qt::LeftButton, {}, r.center());
    QTest::mouseDClick(b.list()->viewport(), Qt::LeftButton, {}, r.center());
    QCOMPARE(chosen.size(), 1);
    QCOMPARE(chosen[0][0].toString(), models.filePath(QStringLiteral("bouncing_ball.acm")));
  }
  // The next time: every thumbnail from the cache, at once, nothing rendered...
  {
    ExamplesBrowser b(models.path(), nullptr, cache.path());
    for (const char* f : {"red_sphere.acm", "bouncing_ball.acm", "example_1bb.acm", "broken.acm"})
      QVERIFY2(b.hasThumbnail(QString::fromLatin1(f)), f);
    QCOMPARE(b.renderer()->pending(), 0);
  }
  // ...unless the model changed: then it is drawn again.
  QVERIFY(
      writeFile(models.filePath(QStringLiteral("red_sphere.acm")), sphere("[0, 0, 1], [0, 0, 0]")));
  {
    ExamplesBrowser b(models.path(), nullptr, cache.path());
    QVERIFY(!b.hasThumbnail(QStringLiteral("red_sphere.acm")));
    QCOMPARE(b.renderer()->pending(), 1);
    QTRY_VERIFY_WITH_TIMEOUT(b.hasThumbnail(QStringLiteral("red_sphere.acm")), 60000);
    QImage blue = b.thumbnail(QStringLiteral("red_sphere.acm"));
    QVERIFY(pixelsNear(blue, 20, 20, 230) > 400);
    QCOMPARE(pixelsNear(blue, 230, 20, 20), 0);
  }
}

// Issue 12 item 9: the examples folder holds the bouncing ball, the quadcopter and the
// Lagrangian pendulum in both dialects; the browser lists every model, says which dialect each
// one uses, and draws the 2015 ones (each run under its own default semantics, Reference 2015)
// as scenes, not error cards.
void ExamplesBrowserTest::theExamplesOfBothDialectsAreShownSideBySide() {
  QDir examples(QStringLiteral(ACUMEN_SOURCE_DIR "/examples"));
  const int all =
      static_cast<int>(examples.entryList({QStringLiteral("*.acm")}, QDir::Files).size());
  QTemporaryDir cache;
  {
    ExamplesBrowser b(examples.path(), nullptr, cache.path());
    QCOMPARE(b.list()->count(), all);
    for (const char* f : {"bouncing_ball", "quadcopter", "lagrange_pendulum"}) {
      QString old = QString::fromLatin1(f) + QStringLiteral(".acm");
      QString modern = QString::fromLatin1(f) + QStringLiteral("_2015.acm");
      QVERIFY2(b.item(old) && b.item(modern), f);
      QVERIFY2(b.item(old)->toolTip().contains(QStringLiteral("(2013 dialect")), f);
      QVERIFY2(b.item(modern)->toolTip().contains(QStringLiteral("(2015 dialect")), f);
    }
  }
  // Thumbnails of the three 2015 models, from a folder of their own (not all 28 drawn).
  QTemporaryDir models;
  const char* modern[] = {"bouncing_ball_2015.acm", "quadcopter_2015.acm",
                          "lagrange_pendulum_2015.acm"};
  for (const char* f : modern) QVERIFY(QFile::copy(example(f), models.filePath(f)));
  ExamplesBrowser b(models.path(), nullptr, cache.path());
  QTRY_VERIFY_WITH_TIMEOUT(b.renderer()->pending() == 0 && b.renderer()->rendered() == 3, 180000);
  for (const char* f : modern) {
    QImage img = b.thumbnail(QString::fromLatin1(f));
    QCOMPARE(img.size(), ThumbnailRenderer::kSize);
    QVERIFY2(img.pixelColor(5, 5) != QColor(236, 240, 246), f);  // a scene, not a card
  }
  // The pendulum's red bob is drawn.
  QVERIFY(pixelsNear(b.thumbnail(QStringLiteral("lagrange_pendulum_2015.acm")), 230, 20, 20) > 10);
}

QTEST_MAIN(ExamplesBrowserTest)
#include "examples_browser_test.moc"
