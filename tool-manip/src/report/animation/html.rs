//! The self-contained HTML page: the background and every frame as SVG groups (the same
//! display lists as the GIF), a few lines of script that show one group at a time, and
//! play/pause, speed and a time slider. `#t=SECONDS` in the URL opens paused at that time.

use std::fmt::Write;

use super::scene::Animation;
use super::shapes::{Px, Shape};

fn points(pts: &[Px]) -> String {
    let mut s = String::with_capacity(pts.len() * 14);
    for p in pts {
        let _ = write!(s, "{:.1},{:.1} ", p[0], p[1]);
    }
    s.pop();
    s
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn svg_shape(out: &mut String, shape: &Shape) {
    match shape {
        Shape::Polygon {
            points: pts,
            fill,
            stroke,
        } => {
            let fill = fill.map_or("none".to_owned(), |c| c.hex());
            let stroke = stroke.map_or(String::new(), |(c, w)| {
                format!(" stroke=\"{}\" stroke-width=\"{w}\"", c.hex())
            });
            let _ = write!(
                out,
                "<polygon points=\"{}\" fill=\"{fill}\"{stroke}/>",
                points(pts)
            );
        }
        Shape::Polyline {
            points: pts,
            color,
            width,
        } => {
            let _ = write!(
                out,
                "<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{width}\" \
                 stroke-linejoin=\"round\" stroke-linecap=\"round\"/>",
                points(pts),
                color.hex()
            );
        }
        Shape::Disc {
            center,
            radius,
            color,
        } => {
            let _ = write!(
                out,
                "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"{radius}\" fill=\"{}\"/>",
                center[0],
                center[1],
                color.hex()
            );
        }
        Shape::Text {
            at,
            text,
            color,
            size,
        } => {
            // `size` is the cap height; the font size is about 1.4 times it.
            let _ = write!(
                out,
                "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"{:.1}\" fill=\"{}\">{}</text>",
                at[0],
                at[1] + size,
                size * 1.4,
                color.hex(),
                escape(text)
            );
        }
    }
}

const SCRIPT: &str = r#"
const g = Array.from(document.querySelectorAll('g.f')), ts = g.map(e => +e.dataset.t);
const slider = document.getElementById('slider'), play = document.getElementById('play');
const speed = document.getElementById('speed'), clock = document.getElementById('clock');
let i = 0, playing = true, t = ts[0], last = null;
slider.max = g.length - 1;
function at(time) { let k = 0; while (k + 1 < ts.length && ts[k + 1] <= time + 1e-9) k++; return k; }
function show(k) {
  g[i].style.display = 'none'; i = k; g[i].style.display = '';
  slider.value = k; clock.textContent = 't = ' + ts[k].toFixed(1) + ' s';
}
function tick(now) {
  if (playing && last !== null) {
    t += (now - last) / 1000 * speed.value;
    if (t > ts[ts.length - 1]) t = ts[0];
    show(at(t));
  }
  last = now; requestAnimationFrame(tick);
}
play.onclick = () => { playing = !playing; play.textContent = playing ? 'pause' : 'play'; };
slider.oninput = () => { t = ts[+slider.value]; show(+slider.value); };
const m = location.hash.match(/t=([0-9.eE+-]+)/);
if (m) { playing = false; play.textContent = 'play'; t = +m[1]; }
show(at(t));
requestAnimationFrame(tick);
"#;

pub fn html_page(animation: &Animation, title: &str) -> String {
    let (w, h) = (animation.width, animation.height);
    let mut out = String::with_capacity(2000 * (animation.frames.len() + 1));
    let _ = write!(
        out,
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{}</title>\n<style>\
         body{{margin:0;font-family:sans-serif}}svg{{display:block}}\
         svg text{{font-family:monospace;white-space:pre}}#controls{{padding:6px}}</style>\
         </head>\n<body>\n<svg id=\"scene\" xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" \
         height=\"{h}\" viewBox=\"0 0 {w} {h}\" data-px-per-m=\"{:.6}\" data-origin-px=\"{:.3},{:.3}\">\n\
         <rect width=\"{w}\" height=\"{h}\" fill=\"#ffffff\"/>\n<g>",
        escape(title),
        animation.view.px_per_m,
        animation.view.origin_px[0],
        animation.view.origin_px[1],
    );
    for s in &animation.background {
        svg_shape(&mut out, s);
    }
    out.push_str("</g>\n");
    for f in &animation.frames {
        let _ = write!(
            out,
            "<g class=\"f\" data-t=\"{:.3}\" style=\"display:none\">",
            f.t_s
        );
        for s in &f.shapes {
            svg_shape(&mut out, s);
        }
        out.push_str("</g>\n");
    }
    let speeds = [1.0, 5.0, 20.0, 50.0, 100.0];
    let default = animation.options.speed;
    let _ = write!(
        out,
        "</svg>\n<div id=\"controls\"><button id=\"play\">pause</button> speed \
         <select id=\"speed\">"
    );
    let mut listed = false;
    for s in speeds {
        let selected = if (s - default).abs() < 1e-9 {
            listed = true;
            " selected"
        } else {
            ""
        };
        let _ = write!(out, "<option value=\"{s}\"{selected}>{s}×</option>");
    }
    if !listed {
        let _ = write!(
            out,
            "<option value=\"{default}\" selected>{default}×</option>"
        );
    }
    let _ = write!(
        out,
        "</select> <input id=\"slider\" type=\"range\" min=\"0\" value=\"0\" step=\"1\" \
         style=\"width:50%\"> <span id=\"clock\"></span></div>\n<script>{SCRIPT}</script>\n\
         </body></html>\n"
    );
    out
}
