// docs/reliability.md's rows on flags, and outputs onto what is already there (a user's file, a FIFO, a link, the command's own input).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/app/cli_run.h"
#include "tests/app/reliability/fixture.h"

namespace toponav::test::reliability {

std::vector<Row> flag_rows() {
  const Fixture& f = fixture();
  const std::string vp = f.viewpoint, b = s(f.building);
  return {
      {"`pano --heading nan`", "--heading: not a finite angle in degrees (|value| <= 1e6): nan",
       [=](const fs::path& D) { return "pano " + b + " --viewpoint " + vp + " --heading nan --out " + s(D / "out" / "p.png"); }},
      {"`pano --heading inf`", "--heading: not a finite angle in degrees (|value| <= 1e6): inf",
       [=](const fs::path& D) { return "pano " + b + " --viewpoint " + vp + " --heading inf --out " + s(D / "out" / "p.png"); }},
      {"`pano` of a viewpoint the building lacks", "viewpoint 'nowhere' not found",
       [=](const fs::path& D) { return "pano " + b + " --viewpoint nowhere --out " + s(D / "out" / "p.png"); }},
      {"an unknown agent slot (`--agent G,X`)", "G,X",
       [=](const fs::path& D) { return eval_cmd(f.buildings, f.episodes, D, "G,X"); }},
      {"`eval --out` onto an existing file", "{D}/out",
       [=](const fs::path& D) {
         write(D / "out", "my notes");
         return eval_cmd(f.buildings, f.episodes, D);
       },
       "out"},
      {"`eval --out` a folder holding a user's file", "holds files toponav did not write (notes.txt)",
       [=](const fs::path& D) {
         write(D / "out" / "notes.txt", "mine");
         return eval_cmd(f.buildings, f.episodes, D);
       },
       "out/notes.txt"},
      {"`eval --out` a run whose traces/ holds a user's notes (deleted with the run)", "holds files toponav did not write (traces/notes.txt)",
       [=](const fs::path& D) {
         fs::copy(f.results, D / "out", fs::copy_options::recursive);
         write(D / "out" / "traces" / "notes.txt", "mine");
         return eval_cmd(f.buildings, f.episodes, D);
       },
       "out/traces/notes.txt"},
      {"`gen --out` whose building folder holds a user's notes (deleted with the building)", "holds files toponav did not write (" + f.building.filename().string() + "/notes.txt)",
       [=](const fs::path& D) {
         write(f.copy_building(D) / "notes.txt", "mine");
         return "gen --split test --count 1 --seed 3 --out " + s(D / "buildings");
       },
       "buildings/" + f.building.filename().string() + "/notes.txt"},
      {"`render --results --out` a folder holding a text file named like a video, holiday_2023.mp4 (deleted)", "holds files toponav did not write (holiday_2023.mp4)",
       [=](const fs::path& D) {
         write(D / "out" / "holiday_2023.mp4", "not a video");
         return "render --results " + s(f.results) + " --out " + s(D / "out");
       },
       "out/holiday_2023.mp4"},
      {"`render --trace --out` a folder holding frame_1_notes.png (deleted)", "holds files toponav did not write (frame_1_notes.png)",
       [=](const fs::path& D) {
         write(D / "out" / "frame_1_notes.png", "mine");
         return "render --trace " + s(f.trace) + " --out " + s(D / "out");
       },
       "out/frame_1_notes.png"},
      {"`eval-localizer --cache` a file (it rendered every panorama first)", "afile.txt: --cache: is a file, not a folder for cached panorama sets",
       [=](const fs::path& D) {
         write(D / "afile.txt", "notes");
         return "eval-localizer --buildings " + s(f.buildings) + " --out " + s(D / "out" / "el.json") + " --cache " + s(D / "afile.txt");
       },
       "afile.txt"},
      {"`eval --agent random --predictor` a file that does not exist (never read, exit 0)", "no.tnw",
       [=](const fs::path& D) { return eval_cmd(f.buildings, f.episodes, D, "random") + " --predictor " + s(D / "no.tnw"); }},
      {"`eval --resume` of another run", "cannot resume",
       [=](const fs::path& D) {
         f.stopped_run(D / "out");
         return eval_cmd(f.buildings, f.episodes, D, "G*,P*") + " --resume";
       },
       "out/run.json"},
      {"`eval --shard 4/4`", "--shard 4/4: I counts from 0",
       [=](const fs::path& D) { return eval_cmd(f.buildings, f.episodes, D) + " --shard 4/4"; }},
      {"`eval --threads 100000`", "--threads",
       [=](const fs::path& D) { return eval_cmd(f.buildings, f.episodes, D) + " --threads 100000"; }},
      {"`episodes --count 2147483647`", "--count",
       [=](const fs::path& D) { return "episodes --buildings " + s(f.buildings) + " --count 2147483647 --out " + s(D / "out"); }},
      {"`train perception --lr nan`", "--lr: 'nan' is not a finite number",
       [=](const fs::path& D) { return "train perception --buildings " + s(f.buildings) + " --lr nan --out " + s(D / "out"); }},
      {"`train perception --lr 1e30`", "--lr",
       [=](const fs::path& D) { return "train perception --buildings " + s(f.buildings) + " --lr 1e30 --out " + s(D / "out"); }},
      {"`render --override` at a step past the end", "--override",
       [=](const fs::path& D) { return "render --trace " + s(f.trace) + " --override 999:STOP --out " + s(D / "out"); }},
      {"`merge` with a shard missing", "shard 1/2 missing",
       [=](const fs::path& D) {
         const auto r = toponav::test::run_toponav("reliability", eval_cmd(f.buildings, f.episodes, D / "s0") + " --shard 0/2", env());
         EXPECT_EQ(r.code, 0) << r.err;
         return "merge " + s(D / "s0" / "out") + " --out " + s(D / "out");
       }},
      {"an unknown flag", "--no-such-flag",
       [=](const fs::path& D) { return "info " + s(D) + " --no-such-flag"; }},
      // found by a hostile-input sweep on 2026-12-24 (session 28)
      {"`pano --out` a FIFO (a device node was replaced by the PNG)", "pipe.png: is a FIFO, not a regular file",
       [=](const fs::path& D) {
         EXPECT_EQ(::mkfifo((D / "pipe.png").c_str(), 0666), 0);
         return "pano " + b + " --viewpoint " + vp + " --size 8x4 --out " + s(D / "pipe.png");
       }},
      {"`pano --out` a symbolic link to nothing", "link.png: is a symbolic link to nothing",
       [=](const fs::path& D) {
         fs::create_symlink(D / "out" / "none.png", D / "link.png");
         return "pano " + b + " --viewpoint " + vp + " --size 8x4 --out " + s(D / "link.png");
       }},
      {"`eval --max-steps 0`", "--max-steps: Value 0 not in range 1 to 100000",
       [=](const fs::path& D) { return eval_cmd(f.buildings, f.episodes, D) + " --max-steps 0"; }},
      {"`episodes --out` onto a user's notes (they were replaced)", "notes.txt: exists and is not a JSON file",
       [=](const fs::path& D) {
         write(D / "notes.txt", "my notes");
         return "episodes --buildings " + s(f.buildings) + " --count 2 --out " + s(D / "notes.txt");
       },
       "notes.txt"},
      {"`pano --out` onto a user's text file", "a.png: exists and is not a PNG image",
       [=](const fs::path& D) {
         write(D / "a.png", "not a picture");
         return "pano " + b + " --viewpoint " + vp + " --size 8x4 --out " + s(D / "a.png");
       },
       "a.png"},
      {"`eval --shard ''` (it ran unsharded)", "--shard: is empty",
       [=](const fs::path& D) { return eval_cmd(f.buildings, f.episodes, D) + " --shard ''"; }},
      {"`map --floor -5` (drew every floor, exit 0)", "--floor -5: no such floor (floors: 0",
       [=](const fs::path& D) { return "map " + b + " --floor -5 --out " + s(D / "out" / "m.png"); }},
      {"`episodes --out` the building.json of its own --buildings (it was replaced)", "building.json: is also this command's output, which it replaces",
       [=](const fs::path& D) {
         const fs::path c = f.copy_building(D);
         return "episodes --buildings " + s(c.parent_path()) + " --task area --count 2 --out " + s(c / "building.json");
       }, "buildings/" + f.building.filename().string() + "/building.json"},
      {"`eval --episodes E --out E --force` (the episodes file was replaced by results)", "e.json: is also this command's output, which it replaces",
       [=](const fs::path& D) {
         fs::copy_file(f.episodes, D / "e.json");
         return "eval --buildings " + s(f.buildings) + " --episodes " + s(D / "e.json") + " --agent G*,P*,M --quiet --out " +
                s(D / "e.json") + " --force";
       }, "e.json"},
      {"`merge S0 S1 --out S0` (shard 0 was replaced by the merge)", "run.json: lies inside this command's output",
       [=](const fs::path& D) {
         for (int i = 0; i < 2; ++i) {
           const auto r = toponav::test::run_toponav(
               "reliability", eval_cmd(f.buildings, f.episodes, D / (i == 0 ? "s0" : "s1")) + (i == 0 ? " --shard 0/2" : " --shard 1/2"), env());
           EXPECT_EQ(r.code, 0) << r.err;
         }
         return "merge " + s(D / "s0" / "out") + " " + s(D / "s1" / "out") + " --out " + s(D / "s0" / "out");
       }, "s0/out/run.json"},
      {"`eval-mapping --append-md` a FIFO (it waited for a reader forever)", "pipe.md: is a FIFO",
       [=](const fs::path& D) {
         EXPECT_EQ(::mkfifo((D / "pipe.md").c_str(), 0666), 0);
         return "eval-mapping --results " + s(f.results) + " --append-md " + s(D / "pipe.md") + " --out " + s(D / "out" / "m.json");
       }},
      {"`eval-mapping --append-md` a JSON file (a table was appended to it)", "e.json: exists and is a JSON file, not Markdown to append to",
       [=](const fs::path& D) {
         fs::copy_file(f.episodes, D / "e.json");
         return "eval-mapping --results " + s(f.results) + " --append-md " + s(D / "e.json") + " --out " + s(D / "out" / "m.json");
       }, "e.json"},
      {"`eval-mapping --out F --append-md F`", "is given as both --out and --append-md",
       [=](const fs::path& D) {
         return "eval-mapping --results " + s(f.results) + " --append-md " + s(D / "out" / "m.json") + " --out " + s(D / "out" / "m.json");
       }},
      {"`train perception --out F --curve F` (the weights were lost)", "is given as both --out and --curve",
       [=](const fs::path& D) {
         return "train perception --buildings " + s(f.buildings) + " --epochs 1 --quiet --out " + s(D / "out" / "w.png") + " --curve " + s(D / "out" / "w.png");
       }},
      {"`pano --heading ''` (it rendered at 0 degrees)", "--heading: is empty",
       [=](const fs::path& D) { return "pano " + b + " --viewpoint " + vp + " --heading '' --out " + s(D / "out" / "p.png"); }},
      {"`render --results R --episode ''` (it rendered every episode)", "--episode: is empty",
       [=](const fs::path& D) { return "render --results " + s(f.results) + " --episode '' --out " + s(D / "out"); }},
      {"`pano --out` a loop of symbolic links", "loop.png: is a loop of symbolic links",
       [=](const fs::path& D) {
         fs::create_symlink(D / "loop.png", D / "loop.png");
         return "pano " + b + " --viewpoint " + vp + " --size 8x4 --out " + s(D / "loop.png");
       }},
      {"`eval-mapping` given one run twice (scored twice)", "is given twice as --results",
       [=](const fs::path& D) {
         return "eval-mapping --results " + s(f.results) + " --results " + s(f.results) + "/. --out " + s(D / "out" / "m.json");
       }},
      {"`plot --buildings` a file (exit 0 with a warning)", "--buildings: not a folder of buildings",
       [=](const fs::path& D) { return "plot --results " + s(f.results) + " --buildings " + s(f.episodes) + " --out " + s(D / "out"); }},
      {"`train markov --lr 0.1` (an option of another variant, accepted and ignored)", "train markov: --lr is an option of train perception only",
       [=](const fs::path& D) { return "train markov --buildings " + s(f.buildings) + " --lr 0.1 --out " + s(D / "out" / "t.json"); }},
      {"`experiment ablation --max-steps 3` (ignored: a row's steps are 15 or 50)", "experiment ablation: --max-steps is an option of experiment area-goal-rooms only",
       [=](const fs::path& D) {
         return "experiment ablation --buildings " + s(f.buildings) + " --episodes " + s(f.episodes) + " --max-steps 3 --out " + s(D / "out");
       }},
      {"`train navigator --level room --count 5` (episodes are generated at viewpoint level only)",
       "train navigator --level room: --count is an option of train navigator --level viewpoint only",
       [=](const fs::path& D) { return "train navigator --level room --buildings " + s(f.buildings) + " --count 5 --out " + s(D / "out" / "n.tnw"); }},
      {"`experiment area-goal-rooms --rows random --predictor` a file that does not exist (no row has G; exit 0)", "no.tnw: cannot open weight file",
       [=](const fs::path& D) {
         return "experiment area-goal-rooms --train " + s(f.buildings) + " --eval " + s(f.buildings) + " --rows random --predictor " +
                s(D / "no.tnw") + " --quiet --out " + s(D / "out");
       }},
      {"`plot --results R --results R/` (a run compared with itself)", "is given twice as --results",
       [=](const fs::path& D) { return "plot --results " + s(f.results) + " --results " + s(f.results) + "/ --out " + s(D / "out"); }},
      {"`import-mp3d --out` its own `--connectivity` folder, `--force` (a progress line came first)", "is also this command's output",
       [=](const fs::path& D) {
         const std::string scan = f.building.filename().string();
         fs::create_directories(D / "conn");
         fs::copy_file(f.building / "connectivity.json", D / "conn" / (scan + "_connectivity.json"));
         return "import-mp3d --connectivity " + s(D / "conn") + " --labels " + s(f.building / "vp2room_label.json") + " --force --out " +
                s(D / "conn");
       },
       "conn/" + f.building.filename().string() + "_connectivity.json"},
      {"`import-mesh`: a region name holding a newline (the message split over two lines)", "region 0: \"name\" holds a control character",
       [=](const fs::path& D) {
         json j = json::parse(read(fs::path(TOPONAV_SOURCE_DIR) / "resources/samples/house_regions.json"));
         j["regions"][0]["name"] = "living\nroom";
         write(D / "regions.json", j.dump());
         return "import-mesh " + s(fs::path(TOPONAV_SOURCE_DIR) / "resources/samples/house.glb") + " --regions " + s(D / "regions.json") +
                " --out " + s(D / "out");
       }},
      {"`train view --calibrate` the `--buildings` folder (its fit was reported as on held-out views)", "--calibrate: building " + f.building.filename().string() + " is also in --buildings",
       [=](const fs::path& D) {
         return "train view --buildings " + s(f.buildings) + " --calibrate " + s(f.buildings) + " --epochs 1 --quiet --out " + s(D / "out" / "v.tnw");
       }},
      {"`eval-colour --train B --test B/` (the training set scored as the test set)", "--test: building " + f.building.filename().string() + " is also in --train",
       [=](const fs::path& D) { return "eval-colour --train " + s(f.buildings) + " --test " + s(f.buildings) + "/ --quiet --out " + s(D / "out" / "c.json"); }},
      {"`diff` (or `merge`, `plot`) of a run whose outcomes.json was edited to success without oracle_success (a merge scored SR above OSR)", "\"success\" is true but \"oracle_success\" is false",
       [=](const fs::path& D) {
         fs::copy(f.results, D / "edited", fs::copy_options::recursive);
         json o = json::parse(read(D / "edited" / "outcomes.json"));
         o[0]["success"] = true;
         o[0]["oracle_success"] = false;
         o[0]["grounded"] = false;
         write(D / "edited" / "outcomes.json", o.dump(1));
         return "diff " + s(f.results) + " " + s(D / "edited");
       }},
      {"`experiment area-goal-rooms --predictor F --predictor-iterations N` (N was ignored: no CGGN is trained when one is given)", "--predictor-iterations excludes --predictor",
       [=](const fs::path& D) {
         return "experiment area-goal-rooms --train " + s(f.buildings) + " --eval " + s(f.buildings) + " --predictor " +
                s(fs::path(TOPONAV_SOURCE_DIR) / "resources/models/predictor.tnw") + " --predictor-iterations 10 --out " + s(D / "out");
       }},
      {"`train predictor --init F --hidden 32` where F's nodes have 64 numbers (the net it starts from keeps its sizes)", "has --hidden 64, not 32",
       [=](const fs::path& D) {
         return "train predictor --buildings " + s(f.buildings) + " --init " + s(fs::path(TOPONAV_SOURCE_DIR) / "resources/models/predictor.tnw") +
                " --hidden 32 --iterations 1 --out " + s(D / "out" / "p.tnw");
       }},
      {"`train predictor --init` the view model's weight file (not a CGGN)", "view.tnw",
       [=](const fs::path& D) {
         return "train predictor --buildings " + s(f.buildings) + " --init " + s(fs::path(TOPONAV_SOURCE_DIR) / "resources/models/view.tnw") +
                " --iterations 1 --out " + s(D / "out" / "p.tnw");
       }},
      {"a path holding a newline (`--episodes 'no<newline>such.json'`: the message split over two lines)", "no\\nsuch.json: cannot be read",
       [=](const fs::path& D) {
         return "eval --buildings " + s(f.buildings) + " --episodes '" + s(D) + "/no\nsuch.json' --agent G*,P*,M --quiet --out " +
                s(D / "out");
       }},
      {"a whole number in hexadecimal or with a leading zero (`--seed 0x10` ran seed 16, `--seed 010` seed 8: CLI11 reads base 0)",
       "--seed: '0x10' is not a whole number in decimal digits",
       [=](const fs::path& D) { return "episodes --buildings " + s(f.buildings) + " --count 2 --seed 0x10 --out " + s(D / "out" / "e.json"); }},
      {"an empty value of a range-checked option (`--max-steps ''` read \"Value  not in range\")", "--max-steps: is empty",
       [=](const fs::path& D) { return eval_cmd(f.buildings, f.episodes, D) + " --max-steps ''"; }},
      {"`eval --out` a run holding a user's hidden `.notes.tmp1` and `.photos.tmp-2023/` (taken for toponav's temp files and deleted, exit 0)",
       "holds files toponav did not write (.notes.tmp1, .photos.tmp-2023/)",
       [=](const fs::path& D) {
         fs::copy(f.results, D / "out", fs::copy_options::recursive);
         write(D / "out" / ".notes.tmp1", "mine");
         fs::create_directories(D / "out" / ".photos.tmp-2023");
         write(D / "out" / ".photos.tmp-2023" / "img.txt", "mine");
         return eval_cmd(f.buildings, f.episodes, D);
       },
       "out/.photos.tmp-2023/img.txt"},
      {"`eval --out out/ghost/../run` where `out/ghost` does not exist (the run went on and left `out/ghost/` made)", "goes through",
       [=](const fs::path& D) {
         return "eval --buildings " + s(f.buildings) + " --episodes " + s(f.episodes) + " --agent G*,P*,M --quiet --out " +
                s(D / "out" / "ghost" / ".." / "run");
       }},
      {"`plot --buildings` a folder without the traces' buildings (exit 0, the floor charts dropped)", "lacks building",
       [=](const fs::path& D) {
         fs::create_directories(D / "empty");
         return "plot --results " + s(f.results) + " --buildings " + s(D / "empty") + " --out " + s(D / "out");
       }},
      {"`render --results --buildings` a folder without the traces' buildings (exit 0, videos of placeholders)", "lacks building",
       [=](const fs::path& D) {
         fs::create_directories(D / "empty");
         return "render --results " + s(f.results) + " --buildings " + s(D / "empty") + " --out " + s(D / "out");
       }},
      {"`diff R R/` (or `render --results R --results R`, `gui`: a run against itself, exit 0)", "is the same run as",
       [=](const fs::path&) { return "diff " + s(f.results) + " " + s(f.results) + "/"; }},
      {"`export --out` another trace of the run (refused as JSON \"not laid out as toponav writes one\", a wrong reason)",
       "exists and is an episode trace, which export does not replace",
       [=](const fs::path& D) {
         fs::copy(f.results, D / "out", fs::copy_options::recursive);
         return "export --trace " + s(f.trace) + " --step 0 --out " + s(D / "out" / "traces" / "0_0.json");
       },
       "out/traces/0_0.json"},
      {"`eval --view-evidence nan` (the weight of the views towards a viewpoint in its camera)", "--view-evidence",
       [=](const fs::path& D) {
         return "eval --buildings " + s(f.buildings) + " --episodes " + s(f.episodes) + " --view-evidence nan --out " + s(D / "out");
       }},
  };
}

}  // namespace toponav::test::reliability
