//! Passes, time budgets, continuing a stored render, and the memory check.

use super::*;
use crate::checkpoint::{self, Settings};
use crate::test_scenes::cornell_xml;
use std::path::Path;

fn scene(xml: &str) -> Scene {
    let tree = plt_xml::load_str(xml, Path::new("test.xml"), &Default::default()).unwrap();
    Scene::build(&tree).unwrap()
}

fn bdpt(xml: String) -> String {
    xml.replace(r#"<integrator type="path">"#, r#"<integrator type="bdpt">"#)
}

fn bits(img: &Image) -> Vec<u32> {
    img.data.iter().map(|v| v.to_bits()).collect()
}

/// A render stopped after some passes (its sums written to a file and read back) and continued
/// gives bit-for-bit the image of the uninterrupted render: the continuation takes exactly the
/// sample indices that were missing (none twice, none left out: a repeated or skipped index would
/// change the sums), and the file keeps the sums exactly. For path (box filter) and bdpt (gaussian,
/// with the splat film).
#[test]
fn continued_render_equals_uninterrupted_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    for xml in [
        cornell_xml(12, 10, 7, "box"),
        bdpt(cornell_xml(12, 10, 7, "gaussian")),
    ] {
        let s = scene(&xml);
        let opts = RenderOptions {
            pass_spp: Some(2),
            threads: 2,
            tile_size: 8,
            ..Default::default()
        };
        let mut saved = None;
        let full = render_resumable(&s, &opts, None, &|_| {}, &mut |acc, info| {
            if info.passes == 2 {
                saved = Some(acc.clone());
            }
            Ok(())
        })
        .unwrap();
        assert_eq!(full.stats.passes, 4, "7 spp in passes of 2");
        assert_eq!(full.accumulation.spp(), 7);
        let saved = saved.unwrap();
        assert_eq!(saved.spp(), 4);
        let file = dir.path().join("ck.exr");
        checkpoint::write(&file, &saved, &Settings::default(), &s.film.output).unwrap();
        let (stored, _) = checkpoint::read(&file, &s.film.filter).unwrap();
        assert_eq!(stored, saved, "the file keeps the sums exactly");
        let one_thread = RenderOptions {
            threads: 1,
            ..opts.clone()
        };
        let cont =
            render_resumable(&s, &one_thread, Some(stored), &|_| {}, &mut |_, _| Ok(())).unwrap();
        assert_eq!(cont.stats.passes, 2);
        assert_eq!(
            cont.stats.samples,
            12 * 10 * 3,
            "only the missing 3 spp are rendered"
        );
        assert_eq!(cont.accumulation.ranges, full.accumulation.ranges);
        assert_eq!(bits(&cont.image), bits(&full.image));
        // a different seed cannot continue it
        let e = render_resumable(
            &s,
            &RenderOptions {
                seed: Some(99),
                ..opts.clone()
            },
            Some(saved),
            &|_| {},
            &mut |_, _| Ok(()),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("seed"), "{e}");
    }
}

/// Past the first block of `sampleCount` indices (a continued render asking for more than it
/// started with) the samples are fresh: 4 + 4 spp in one sequence of blocks of 4 equal, in
/// expectation, a render of 8, and differ from rendering the first 4 twice.
#[test]
fn samples_past_the_first_block_are_new() {
    let s = scene(&cornell_xml(8, 8, 4, "box"));
    let four = render(
        &s,
        &RenderOptions {
            threads: 1,
            ..Default::default()
        },
        &|_| {},
    )
    .unwrap();
    let eight = render_resumable(
        &s,
        &RenderOptions {
            spp_override: Some(8),
            threads: 1,
            ..Default::default()
        },
        Some(four.accumulation.clone()),
        &|_| {},
        &mut |_, _| Ok(()),
    )
    .unwrap();
    assert_eq!(eight.accumulation.spp(), 8);
    assert_eq!(eight.stats.samples, 8 * 8 * 4);
    // had the second half repeated the first, every pixel would equal the 4 spp one
    let same = four
        .image
        .data
        .iter()
        .zip(&eight.image.data)
        .filter(|(a, b)| a == b)
        .count();
    assert!(
        same < four.image.data.len() / 4,
        "{same} of {} values unchanged",
        four.image.data.len()
    );
}

/// The stopping rule on synthetic pass times: whatever the pass durations, the render ends within
/// one pass of the budget, and always renders at least one pass.
#[test]
fn time_budget_ends_within_one_pass() {
    let ms = Duration::from_millis;
    for (budget, durations) in [
        (ms(100), vec![ms(7); 40]),
        (ms(100), (1..40).map(ms).collect::<Vec<_>>()),
        (ms(100), vec![ms(30), ms(5), ms(80), ms(10), ms(10), ms(10)]),
        (ms(10), vec![ms(500)]),
    ] {
        let (mut elapsed, mut last, mut passes) = (Duration::ZERO, Duration::ZERO, 0u32);
        for d in &durations {
            if !budget_allows_next_pass(budget, elapsed, last, passes) {
                break;
            }
            elapsed += *d;
            last = *d;
            passes += 1;
        }
        assert!(passes >= 1);
        let longest = durations[..passes as usize].iter().max().unwrap();
        assert!(
            elapsed <= budget + *longest,
            "{elapsed:?} over {budget:?} by more than {longest:?}"
        );
        if (passes as usize) < durations.len() {
            assert!(elapsed + last > budget, "stopped early at {elapsed:?}");
        }
    }
}

/// A zero budget renders exactly one whole pass (the rule's first pass), and the spp reported is
/// that of the passes done.
#[test]
fn zero_time_budget_renders_one_whole_pass() {
    let s = scene(&cornell_xml(8, 8, 64, "box"));
    let r = render(
        &s,
        &RenderOptions {
            time_budget: Some(Duration::ZERO),
            pass_spp: Some(3),
            ..Default::default()
        },
        &|_| {},
    )
    .unwrap();
    assert_eq!((r.stats.passes, r.stats.spp), (1, 3));
    assert_eq!(r.stats.samples, 8 * 8 * 3);
}

/// A film far beyond the machine's memory (the largest hdrfilm, 65536², needs about 340 GB) is
/// refused before anything is allocated, naming the film size and the estimate.
#[test]
fn a_film_beyond_the_machines_memory_is_refused() {
    let s = scene(&cornell_xml(65536, 65536, 1, "box"));
    let need = crate::memory::estimate(65536, 65536, 0, false, 16, 2, 64, 0).total();
    match crate::memory::available_bytes() {
        Some(avail) if avail < need => {
            let e = render(&s, &RenderOptions::default(), &|_| {})
                .unwrap_err()
                .to_string();
            assert!(e.contains("65536x65536") && e.contains("GiB"), "{e}");
        }
        _ => eprintln!("skipped: this machine has no MemAvailable or more than {need} bytes"),
    }
}
