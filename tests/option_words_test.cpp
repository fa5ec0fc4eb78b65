// workflow/option_words: the fit's and a lab file's options as words, the same for every front end.
#include "swelldem/workflow/option_words.hpp"

#include <gtest/gtest.h>

#include "swelldem/error.hpp"

namespace swelldem {
namespace {

TEST(OptionWords, DefaultsAreTheFitDefaults) {
  const fit::FitOptions f = fit_options(FitWords{});
  const fit::FitOptions d;
  EXPECT_EQ(f.choose_beta, d.choose_beta);
  EXPECT_EQ(f.starts, d.starts);
  EXPECT_EQ(f.max_iterations, d.max_iterations);
  EXPECT_EQ(f.fixed, d.fixed);
}

TEST(OptionWords, HowBetaIsChosen) {
  FitWords w;
  w.beta = "free";
  EXPECT_FALSE(fit_options(w).fixed.beta_k.has_value());
  w.beta = "fixed";
  EXPECT_FALSE(fit_options(w).choose_beta);
  FitWords fix_alone;
  fix_alone.fix = {"beta_k=0.2"};
  const auto f = fit_options(fix_alone);
  EXPECT_FALSE(f.choose_beta);  // --fix beta_k=V alone means --beta fixed
  EXPECT_EQ(f.fixed.beta_k, 0.2);
  fix_alone.beta_given = true;  // --beta auto given: V is the fallback of the choice
  EXPECT_TRUE(fit_options(fix_alone).choose_beta);
}

TEST(OptionWords, ContradictionsAndRangesAreRefusedByName) {
  FitWords w;
  w.beta = "free";
  w.fix = {"beta_k=0.1"};
  EXPECT_THROW(fit_options(w), InputError);
  FitWords both;
  both.fix = {"gamma_k=3"};
  both.free = {"gamma_k"};
  EXPECT_THROW(fit_options(both), InputError);
  FitWords starts;
  starts.starts = 0;
  try {
    fit_options(starts);
    FAIL() << "starts = 0 was taken";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--starts:", 0), 0u) << e.what();
  }
  FitWords mode;
  mode.mode = "three-stage";
  EXPECT_THROW(fit_options(mode), InputError);
}

TEST(OptionWords, ReadingWords) {
  EXPECT_EQ(separator_of(";"), ';');
  EXPECT_EQ(separator_of("tab"), '\t');
  EXPECT_EQ(separator_of("|"), 0);
  const io::ReadOptions r = read_options(ReadWords{{"force=Load:N"}, 3, "semicolon", ","});
  EXPECT_EQ(r.delimiter, ';');
  EXPECT_EQ(r.decimal, ',');
  EXPECT_EQ(r.header_row, 3);
  ASSERT_EQ(r.columns.size(), 1u);
  EXPECT_EQ(r.columns[0].role, "force");
  EXPECT_THROW(read_options(ReadWords{{}, 0, "|", ""}), InputError);
  EXPECT_THROW(read_options(ReadWords{{}, 0, "", ";"}), InputError);
}

}  // namespace
}  // namespace swelldem
