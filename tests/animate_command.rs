//! `animate`: the GIF decodes with the expected frames and size and shows the box corner B
//! where the plant put it; the HTML page, screenshotted by headless Chromium, shows the box
//! at θ_O; bad directories, truncated CSVs and NaN rows are invalid input and write nothing.

mod common;

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use common::{assert_exit, run_in, stderr, Scratch};
use tool_manip::report::animation::Color;

/// P0's box (MODEL.md §2.8).
const BOX_M: [f64; 2] = [0.10, 0.15];

struct Image {
    width: usize,
    height: usize,
    rgb: Vec<[u8; 3]>,
}

impl Image {
    fn at(&self, x: usize, y: usize) -> [u8; 3] {
        self.rgb[y * self.width + x]
    }

    /// Pixels within `tol` per channel of `color`, as (x, y) pixel centres.
    fn matching(&self, color: [u8; 3], tol: u8) -> Vec<[f64; 2]> {
        let mut out = Vec::new();
        for y in 0..self.height {
            for x in 0..self.width {
                let p = self.at(x, y);
                if (0..3).all(|i| p[i].abs_diff(color[i]) <= tol) {
                    out.push([x as f64 + 0.5, y as f64 + 0.5]);
                }
            }
        }
        out
    }
}

/// Every frame of the GIF, composited (sub-rectangles drawn over the previous frame).
fn decode_gif(path: &Path) -> Vec<Image> {
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options
        .read_info(std::fs::File::open(path).expect("gif opens"))
        .expect("gif header");
    let (w, h) = (decoder.width() as usize, decoder.height() as usize);
    let mut canvas = vec![[0u8; 3]; w * h];
    let mut frames = Vec::new();
    while let Some(f) = decoder.read_next_frame().expect("gif frame") {
        let fw = f.width as usize;
        for y in 0..f.height as usize {
            for x in 0..fw {
                let s = &f.buffer[(y * fw + x) * 4..(y * fw + x) * 4 + 3];
                canvas[(y + f.top as usize) * w + x + f.left as usize] = [s[0], s[1], s[2]];
            }
        }
        frames.push(Image {
            width: w,
            height: h,
            rgb: canvas.clone(),
        });
    }
    frames
}

fn decode_png(path: &Path) -> Image {
    let mut decoder = png::Decoder::new(std::fs::File::open(path).expect("png opens"));
    decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = decoder.read_info().expect("png header");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("png frame");
    let channels = info.color_type.samples();
    assert!(channels >= 3, "{:?}", info.color_type);
    let rgb = buf[..info.buffer_size()]
        .chunks_exact(channels)
        .map(|p| [p[0], p[1], p[2]])
        .collect();
    Image {
        width: info.width as usize,
        height: info.height as usize,
        rgb,
    }
}

/// The world → pixel map the page declares on its `<svg>` (the GIF uses the same one).
struct View {
    px_per_m: f64,
    origin: [f64; 2],
}

impl View {
    fn from_html(html: &str) -> Self {
        let attr = |name: &str| {
            let start = html.find(&format!("{name}=\"")).expect(name) + name.len() + 2;
            let len = html[start..].find('"').unwrap();
            html[start..start + len].to_owned()
        };
        let origin: Vec<f64> = attr("data-origin-px")
            .split(',')
            .map(|v| v.parse().unwrap())
            .collect();
        Self {
            px_per_m: attr("data-px-per-m").parse().unwrap(),
            origin: [origin[0], origin[1]],
        }
    }

    fn px(&self, p: [f64; 2]) -> [f64; 2] {
        [
            self.origin[0] + self.px_per_m * p[0],
            self.origin[1] - self.px_per_m * p[1],
        ]
    }
}

/// sim.csv as rows of named numbers (non-numeric fields dropped).
fn sim_rows(path: &Path) -> Vec<HashMap<String, f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    lines
        .map(|l| {
            header
                .iter()
                .zip(l.split(','))
                .filter_map(|(k, v)| v.parse().ok().map(|v| (k.to_string(), v)))
                .collect()
        })
        .collect()
}

/// The row the frame at `t` shows: the last at or before it.
fn row_at(rows: &[HashMap<String, f64>], t: f64) -> &HashMap<String, f64> {
    rows.iter()
        .rev()
        .find(|r| r["t_s"] <= t + 1e-9)
        .unwrap_or(&rows[0])
}

fn rotate(theta: f64, v: [f64; 2]) -> [f64; 2] {
    let (s, c) = theta.sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}

/// World corner B and box centre of a sim.csv row.
fn corner_and_centre(row: &HashMap<String, f64>) -> ([f64; 2], [f64; 2]) {
    let (x, y, th) = (row["pivot_x_m"], row["pivot_y_m"], row["theta_o_rad"]);
    let b = rotate(th, BOX_M);
    let c = rotate(th, [BOX_M[0] / 2.0, BOX_M[1] / 2.0]);
    ([x + b[0], y + b[1]], [x + c[0], y + c[1]])
}

/// The box-coloured pixel farthest along the diagonal from the centre to B: for a rectangle
/// this support point is the corner itself.
fn found_corner(image: &Image, view: &View, row: &HashMap<String, f64>) -> ([f64; 2], [f64; 2]) {
    let (b, c) = corner_and_centre(row);
    let (b_px, c_px) = (view.px(b), view.px(c));
    let u = [b_px[0] - c_px[0], b_px[1] - c_px[1]];
    let box_px = image.matching(Color::BoxFill.rgb(), 0);
    assert!(box_px.len() > 1000, "box pixels: {}", box_px.len());
    let best = box_px
        .into_iter()
        .max_by(|p, q| {
            let d = |p: &[f64; 2]| (p[0] - c_px[0]) * u[0] + (p[1] - c_px[1]) * u[1];
            d(p).total_cmp(&d(q))
        })
        .unwrap();
    (best, b_px)
}

/// Pixel angle of the box from the second moments of its fill: the major axis is the
/// box's height edge (h > w), at θ_O + 90°.
fn box_angle_deg(image: &Image, tol: u8) -> f64 {
    let px = image.matching(Color::BoxFill.rgb(), tol);
    assert!(px.len() > 1000, "box pixels: {}", px.len());
    let n = px.len() as f64;
    // y up, as in the world frame.
    let (mx, my) = px
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p[0] / n, b - p[1] / n));
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for p in &px {
        let (dx, dy) = (p[0] - mx, -p[1] - my);
        sxx += dx * dx;
        syy += dy * dy;
        sxy += dx * dy;
    }
    let major = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    major.to_degrees().rem_euclid(180.0) - 90.0
}

fn simulate(scratch: &Scratch, name: &str, extra: &[&str]) -> PathBuf {
    let mut args = vec!["simulate", "--out", name];
    args.extend_from_slice(extra);
    let out = run_in(scratch.path(), &args);
    assert_exit(&out, 0);
    scratch.path().join(name)
}

#[test]
fn gif_has_the_frames_and_shows_corner_b_where_the_plant_put_it() {
    let scratch = Scratch::new("animate-gif");
    let dir = simulate(&scratch, "sim", &[]);
    let out = run_in(scratch.path(), &["animate", "sim"]);
    assert_exit(&out, 0);
    let frames = decode_gif(&dir.join("animation.gif"));
    let rows = sim_rows(&dir.join("sim.csv"));
    let (t0, t1) = (rows[0]["t_s"], rows[rows.len() - 1]["t_s"]);
    // A frame every speed/fps = 20/10 = 2 simulated seconds from the first row, plus the end.
    let step = 2.0;
    let expected = (0..)
        .take_while(|k| t0 + *k as f64 * step < t1 - 1e-9)
        .count()
        + 1;
    assert_eq!((t0, t1, expected), (0.05, 200.0, 101));
    assert_eq!(frames.len(), expected);
    assert_eq!((frames[0].width, frames[0].height), (640, 520));

    let html = std::fs::read_to_string(dir.join("animation.html")).unwrap();
    let view = View::from_html(&html);
    let mut corners = Vec::new();
    for (k, t) in [(0, t0), (50, t0 + 50.0 * step), (100, t1)] {
        let row = row_at(&rows, t);
        let (found, expected) = found_corner(&frames[k], &view, row);
        let miss = (found[0] - expected[0]).hypot(found[1] - expected[1]);
        // The contact point's disc (radius 3.5 px) and the outline cover the very corner.
        assert!(
            miss < 5.0,
            "frame {k} (t = {t}): corner found at {found:?}, plant's B at {expected:?}"
        );
        corners.push(expected);
    }
    // The box did pivot: B moved by many pixels between the frames.
    let moved = (corners[0][0] - corners[2][0]).hypot(corners[0][1] - corners[2][1]);
    assert!(moved > 30.0, "B moved {moved} px");
    // The GIF's angle agrees with θ_O too (a rendered rectangle, not just one pixel; the
    // force arrow at A covers part of the fill, hence degrees, not tenths).
    let end_theta = row_at(&rows, t1)["theta_o_rad"].to_degrees();
    let angle = box_angle_deg(&frames[100], 0);
    assert!(
        (angle - end_theta).abs() < 3.0,
        "pixel angle {angle:.2}°, θ_O {end_theta:.2}°"
    );

    // Options: a frame every 40/5 = 8 s at 480 × 400.
    let out = run_in(
        scratch.path(),
        &[
            "animate", "sim", "--out", "small", "--fps", "5", "--speed", "40", "--width", "480",
            "--height", "400",
        ],
    );
    assert_exit(&out, 0);
    let small = decode_gif(&scratch.path().join("small/animation.gif"));
    assert_eq!(small.len(), 26);
    assert_eq!((small[0].width, small[0].height), (480, 400));
}

#[test]
fn sim_csv_replay_columns_put_the_tool_tip_on_b_and_the_gripper_on_the_grasp() {
    let scratch = Scratch::new("animate-columns");
    let dir = simulate(&scratch, "sim", &["--duration", "5"]);
    let rows = sim_rows(&dir.join("sim.csv"));
    assert_eq!(rows.len(), 100);
    for r in &rows {
        let (b, _) = corner_and_centre(r);
        let tip = [r["tool_x_m"], r["tool_y_m"]];
        assert!((tip[0] - b[0]).hypot(tip[1] - b[1]) < 2e-3, "{r:?}");
        // T1: the grasp centre S is 0.2 m behind the tip along the tool axis (θ_S ≈ 0 here).
        let s = rotate(r["theta_t_rad"], [0.0, -0.2]);
        let gap = (tip[0] + s[0] - r["gripper_x_m"]).hypot(tip[1] + s[1] - r["gripper_y_m"]);
        assert!(gap < 2e-3, "{gap}");
        // The floor carries the box's weight and the push: f_A,y in the 1-5 N range.
        assert!((1.0..5.0).contains(&r["f_a_y_n"]), "{}", r["f_a_y_n"]);
        assert!((r["pivot_y_m"]).abs() < 1e-6);
    }
    // The estimator's box has appeared. After 5 s (θ_O ≈ 2°) the arc pins ĥ and where B is
    // (p̂_A,x + ŵ) to a millimetre; how ŵ and p̂_A,x split that is still open (σ ≈ 1.5 cm).
    let last = &rows[rows.len() - 1];
    assert!((last["est_height_m"] - BOX_M[1]).abs() < 1e-3, "{last:?}");
    let b_x = last["est_pivot_x_m"] + last["est_width_m"];
    assert!((b_x - BOX_M[0]).abs() < 1e-3, "{last:?}");
    assert!((last["est_width_m"] - BOX_M[0]).abs() < 0.05, "{last:?}");
}

fn chromium() -> Option<&'static str> {
    ["chromium", "chromium-browser"].into_iter().find(|c| {
        Command::new(c)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
    })
}

fn screenshot(browser: &str, page: &Path, t: f64, file: &Path, profile: &Path) {
    let url = format!("file://{}#t={t}", page.display());
    let out = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
            "--window-size=640,600",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("--screenshot={}", file.display()))
        .arg(url)
        .output()
        .expect("chromium runs");
    assert!(
        file.is_file(),
        "no screenshot: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn html_in_headless_chromium_shows_the_box_at_theta_o() {
    let Some(browser) = chromium() else {
        println!("SKIPPED: chromium is not installed (scripts/install-deps installs it)");
        return;
    };
    let scratch = Scratch::new("animate-html");
    let dir = simulate(&scratch, "sim", &[]);
    assert_exit(&run_in(scratch.path(), &["animate", "sim"]), 0);
    let page = dir.join("animation.html");
    let html = std::fs::read_to_string(&page).unwrap();
    // Self-contained: nothing is loaded from anywhere.
    assert!(
        !html.contains("src=") && !html.contains("href="),
        "the page loads nothing"
    );
    assert_eq!(html.matches("class=\"f\"").count(), 101);
    let rows = sim_rows(&dir.join("sim.csv"));
    let profile = scratch.path().join("chromium-profile");
    for t in [0.0, 200.0] {
        let shot = scratch.path().join(format!("shot-{t}.png"));
        screenshot(browser, &page, t, &shot, &profile);
        let image = decode_png(&shot);
        let theta = row_at(&rows, t)["theta_o_rad"].to_degrees();
        let angle = box_angle_deg(&image, 6);
        assert!(
            (angle - theta).abs() < 3.0,
            "t = {t}: pixel angle {angle:.2}°, θ_O {theta:.2}°"
        );
    }
}

#[test]
fn plan_animate_writes_the_replay_of_the_plan() {
    let scratch = Scratch::new("animate-plan");
    let out = run_in(scratch.path(), &["plan", "--out", "p", "--animate"]);
    assert_exit(&out, 0);
    let frames = decode_gif(&scratch.path().join("p/animation.gif"));
    // 161 knots over 200 s: frames at 0, 2, ..., 200.
    assert_eq!(frames.len(), 101);
    let html = std::fs::read_to_string(scratch.path().join("p/animation.html")).unwrap();
    assert!(html.contains("plan"));
}

fn assert_invalid(scratch: &Scratch, dir: &str, needle: &str) {
    let out = run_in(scratch.path(), &["animate", dir]);
    assert_exit(&out, 2);
    assert!(stderr(&out).contains(needle), "{}", stderr(&out));
    for f in ["animation.gif", "animation.html"] {
        assert!(!scratch.path().join(dir).join(f).exists(), "{f} written");
    }
    let leftovers: Vec<_> = std::fs::read_dir(scratch.path().join(dir))
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains("tmp"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[test]
fn bad_directories_and_rows_are_invalid_input_and_write_nothing() {
    let scratch = Scratch::new("animate-bad");
    std::fs::create_dir_all(scratch.path().join("empty")).unwrap();
    assert_invalid(&scratch, "empty", "no plan.csv + plan.json and no sim.csv");

    let dir = simulate(&scratch, "sim", &["--duration", "2"]);
    let csv = dir.join("sim.csv");
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();

    // Cut in the middle of line 20 (the header is line 1).
    let cut = lines[..19].join("\n") + "\n" + &lines[19][..40];
    std::fs::write(&csv, &cut).unwrap();
    assert_invalid(&scratch, "sim", "sim.csv line 20:");

    // A NaN where the plant's angle must be, on line 11.
    let mut rows: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    let mut fields: Vec<&str> = lines[10].split(',').collect();
    let col = lines[0]
        .split(',')
        .position(|c| c == "theta_o_rad")
        .unwrap();
    fields[col] = "NaN";
    rows[10] = fields.join(",");
    std::fs::write(&csv, rows.join("\n") + "\n").unwrap();
    assert_invalid(&scratch, "sim", "sim.csv line 11: theta_o_rad is NaN");

    // A file from before the replay columns.
    let old: Vec<String> = lines
        .iter()
        .map(|l| l.split(',').take(23).collect::<Vec<_>>().join(","))
        .collect();
    std::fs::write(&csv, old.join("\n") + "\n").unwrap();
    assert_invalid(&scratch, "sim", "no column `gripper_x_m`");

    // The last row at t = 1e308 s: 5e306 frames, refused before any is built.
    let mut rows: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    let last = rows.len() - 1;
    let mut fields: Vec<&str> = lines[last].split(',').collect();
    fields[0] = "1e308";
    rows[last] = fields.join(",");
    std::fs::write(&csv, rows.join("\n") + "\n").unwrap();
    assert_invalid(&scratch, "sim", "--speed");

    std::fs::write(&csv, &text).unwrap();
    std::fs::write(scratch.path().join("afile"), "x").unwrap();
    for (flag, value) in [("--fps", "0"), ("--speed", "1e-9"), ("--out", "afile")] {
        let out = run_in(scratch.path(), &["animate", "sim", flag, value]);
        assert_exit(&out, 2);
        assert!(stderr(&out).contains(flag), "{}", stderr(&out));
    }

    // A scenario the planner would refuse is refused here too (it used to draw).
    let json_path = dir.join("summary.json");
    let json = std::fs::read_to_string(&json_path).unwrap();
    let mut value: serde_json::Value = serde_json::from_str(&json).unwrap();
    value["scenario"]["object"]["width_m"] = serde_json::json!(-1.0);
    std::fs::write(&json_path, value.to_string()).unwrap();
    assert_invalid(&scratch, "sim", "width_m");
}
