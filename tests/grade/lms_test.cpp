// Grading in an LMS: the tests of a report add up (balance_tests), the
// submission of a folder is found by its content, names stay readable.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <scenetree/grade/grade.hpp>
#include <scenetree/grade/lms.hpp>
#include <scenetree/grade/report.hpp>
#include <scenetree/grade/submission.hpp>

#include "../support/grading.hpp"

namespace scenetree::grade {
namespace {

long long cents(double v) {
  return std::llround(v * 100);
}

// The result of `scores` out of `maxima` (exact values), its score rounded
// as the grader rounds it, balanced.
GradeResult balanced(const std::vector<double>& scores, const std::vector<double>& maxima) {
  GradeResult r;
  double score = 0, max = 0;
  for (std::size_t i = 0; i < scores.size(); ++i) {
    r.tests.push_back({std::to_string(i), scores[i], maxima[i], {}});
    score += scores[i];
    max += maxima[i];
  }
  r.score = std::round(std::max(0.0, score) * 100) / 100;
  r.max_score = std::round(max * 100) / 100;
  std::vector<TestResult> exact = r.tests;
  balance_tests(r);
  long long sum = 0, sum_max = 0;
  for (std::size_t i = 0; i < r.tests.size(); ++i) {
    const TestResult& t = r.tests[i];
    EXPECT_NEAR(std::round(t.score * 100), t.score * 100, 1e-6) << t.name << ": hundredths";
    EXPECT_LE(cents(t.score), cents(t.max_score)) << t.name;
    EXPECT_LE(std::fabs(t.score - exact[i].score), 0.01 + 1e-9) << t.name;
    EXPECT_LE(std::fabs(t.max_score - exact[i].max_score), 0.01 + 1e-9) << t.name;
    if (exact[i].score == exact[i].max_score && exact[i].max_score > 0) {
      EXPECT_EQ(t.score, t.max_score) << t.name << ": full points stay full";
    }
    if (exact[i].score == 0) {
      EXPECT_EQ(t.score, 0) << t.name << ": none stays none";
    }
    sum += cents(t.score);
    sum_max += cents(t.max_score);
  }
  EXPECT_EQ(sum, cents(r.score));
  EXPECT_EQ(sum_max, cents(r.max_score));
  return r;
}

const double kThird = 8.0 / 6;

TEST(BalanceTests, SixEqualSharesAddUp) {
  // BT1's reference: six steps of 8/6 and the result.
  const GradeResult r = balanced({kThird, kThird, kThird, kThird, kThird, kThird, 2},
                                 {kThird, kThird, kThird, kThird, kThird, kThird, 2});
  EXPECT_EQ(r.score, 10);
  EXPECT_EQ(r.tests[0].max_score, 1.34);
  EXPECT_EQ(r.tests[5].max_score, 1.33);
}

TEST(BalanceTests, SomeStepsWrong) {
  for (int right = 0; right <= 6; ++right)
    for (int first = 0; first < 6; ++first) {
      std::vector<double> scores(6, 0), maxima(6, kThird);
      for (int k = 0; k < right; ++k) scores[static_cast<std::size_t>((first + k) % 6)] = kThird;
      scores.push_back(2);
      maxima.push_back(2);
      SCOPED_TRACE(std::to_string(right) + " right from " + std::to_string(first));
      const GradeResult r = balanced(scores, maxima);
      EXPECT_NEAR(r.score, right * kThird + 2, 0.005 + 1e-9);
    }
}

TEST(BalanceTests, PenaltyAndPartialScores) {
  // KD1 with an extra step: five right steps of 1.6, a penalty, the result.
  GradeResult r = balanced({1.6, 1.6, 1.6, 1.6, 1.6, -1.6, 2}, {1.6, 1.6, 1.6, 1.6, 1.6, 0, 2});
  EXPECT_EQ(r.tests[5].score, -1.6);
  EXPECT_EQ(r.score, 8.4);
  // Thirds of a third.
  r = balanced({10.0 / 9, 10.0 / 9, 10.0 / 9}, {10.0 / 3, 10.0 / 3, 10.0 / 3});
  EXPECT_EQ(r.score, 3.33);
  r = balanced({0.5, 2.0 / 3, 0}, {1, 1, 1});
  EXPECT_EQ(r.score, 1.17);
}

TEST(BalanceTests, GradedExercisesAddUp) {
  // Through grade_submission: the reference of every exercise with equal
  // shares that do not end in hundredths.
  for (const char* id : {"BT1", "KD1", "QT1", "BSP1"}) {
    const GradingExercise ex = testing::load(id);
    const GradeResult r = grade_submission(ex, solve(ex));
    long long sum = 0, sum_max = 0;
    for (const TestResult& t : r.tests) {
      sum += cents(t.score);
      sum_max += cents(t.max_score);
      EXPECT_EQ(cents(t.score), cents(t.max_score)) << id << " " << t.name;
    }
    EXPECT_EQ(sum, 1000) << id;
    EXPECT_EQ(sum_max, 1000) << id;
  }
}

TEST(Names, SafeFileNamesKeepTheLetters) {
  EXPECT_EQ(safe_file_name("xnovak01"), "xnovak01");
  EXPECT_EQ(safe_file_name("Jan Novák").substr(0, 10), "Jan_Novak-");
  EXPECT_EQ(safe_file_name("Žluťoučký kůň").substr(0, 14), "Zlutoucky_kun-");
  EXPECT_NE(safe_file_name("Novák"), safe_file_name("Novak"));
  EXPECT_EQ(safe_file_name("日本").substr(0, 3), "__-");
}

TEST(SubmissionDir, FoundByContentNewestFirst) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("scenetree-lms-test-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "sub");
  const auto write = [&](const std::string& name, const std::string& text, int age) {
    std::ofstream(dir / name, std::ios::binary) << text;
    std::filesystem::last_write_time(
        dir / name, std::filesystem::file_time_type::clock::now() - std::chrono::hours(age));
  };
  write("notes.md", "Some notes.\n", 0);
  write("photo.png", std::string("\x89PNG\r\n\x1a\n\0\0", 10), 0);
  write("old answer.txt", "student a\n1: both; stack 2 A\n", 5);
  write("sub/new answer.txt", "student b\n1: both; stack 2 A\n", 1);
  write("other.txt", "exercise SD1\nstudent c\n", 0);
  write(".hidden.txt", "student d\n", 0);
  const std::vector<Candidate> found = find_submissions(dir.string(), "KD1");
  std::vector<std::string> names;
  for (const Candidate& c : found) names.push_back(c.relative);
  EXPECT_EQ(names, (std::vector<std::string>{"sub/new answer.txt", "old answer.txt", "other.txt",
                                             "notes.md"}));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace scenetree::grade
