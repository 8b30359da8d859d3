//! Unit tests of `montecarlo`.

use super::*;

/// A file system that fills up: accepts `room` bytes, then fails like a full disk.
struct FullAfter {
    room: usize,
    taken: std::sync::Arc<Mutex<Vec<u8>>>,
}

impl Write for FullAfter {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let mut taken = self.taken.lock().unwrap();
        let n = buf.len().min(self.room - taken.len());
        if n == 0 && !buf.is_empty() {
            return Err(std::io::Error::from(std::io::ErrorKind::StorageFull));
        }
        taken.extend_from_slice(&buf[..n]);
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

#[test]
fn a_full_disk_stops_the_campaign_at_once_keeping_the_whole_rows_written() {
    // The reproducer: the write error surfaced only after every run was computed.
    let campaign = Campaign::new(CampaignSpec {
        text: include_str!("../../../../../scenarios/sara-mc.toml").to_owned(),
        origin: "sara-mc.toml".to_owned(),
        files: scenario_files(Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenarios/sara-mc.toml"
        ))),
        overrides: vec![],
        phases: vec![PhaseName::Separation],
        seed: 3,
        runs: 4000,
    })
    .unwrap();
    let todo: Vec<u64> = (0..4000).collect();
    let taken = std::sync::Arc::new(Mutex::new(Vec::new()));
    let disk = FullAfter {
        room: 20_000,
        taken: taken.clone(),
    };
    let stop = AtomicBool::new(false);
    let ran = run_with_partial(&campaign, &todo, Some(disk), &|_, _| {}, false, &stop);
    let rows = ran.rows;
    let error = ran.write_error.expect("the write error is reported");
    assert_eq!(error.kind(), std::io::ErrorKind::StorageFull);
    let threads = rayon::current_num_threads();
    // 20 kB hold a few dozen rows; after the error only the runs under way finish (a
    // buffer's worth of rows, 8 KiB, may have been computed before the first write).
    assert!(
        rows.len() < 200 + 4 * threads,
        "{} of 4000 runs computed after the disk filled up",
        rows.len()
    );
    // What reached the file is whole rows (and one cut short, which resume drops).
    let text = String::from_utf8(taken.lock().unwrap().clone()).unwrap();
    let complete: Vec<&str> = text
        .split_inclusive('\n')
        .filter(|l| l.ends_with('\n'))
        .collect();
    assert!(!complete.is_empty());
    let mut reader = PartialReader::default();
    let rows_read = complete
        .iter()
        .filter(|line| reader.read_line(line.trim_end()).is_some())
        .count();
    // every complete line is a row, or the column list the rows after it name (written once)
    assert_eq!(rows_read + 1, complete.len(), "{text}");
}

#[test]
fn without_a_partial_file_every_run_is_computed() {
    let campaign = Campaign::new(CampaignSpec {
        text: include_str!("../../../../../scenarios/sara-mc.toml").to_owned(),
        origin: "sara-mc.toml".to_owned(),
        files: scenario_files(Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenarios/sara-mc.toml"
        ))),
        overrides: vec![],
        phases: vec![PhaseName::Separation],
        seed: 3,
        runs: 30,
    })
    .unwrap();
    let todo: Vec<u64> = (0..30).collect();
    let stop = AtomicBool::new(false);
    let ran = run_with_partial::<std::io::Sink>(&campaign, &todo, None, &|_, _| {}, false, &stop);
    assert!(ran.write_error.is_none() && ran.requirement_error.is_none());
    assert_eq!(ran.rows.len(), 30);
}

fn env<'a>(vars: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<String> + 'a {
    move |k| {
        vars.iter()
            .find(|(n, _)| *n == k)
            .map(|(_, v)| (*v).to_owned())
    }
}

#[test]
fn slurm_shard_is_one_based_from_the_task_id() {
    let s = ShardArg::Slurm
        .resolve(env(&[
            ("SLURM_ARRAY_TASK_ID", "0"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ]))
        .unwrap();
    assert_eq!(s, Shard { index: 1, count: 3 });
    // --array=1-4: ids 1..4, min 1
    let s = ShardArg::Slurm
        .resolve(env(&[
            ("SLURM_ARRAY_TASK_ID", "4"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ]))
        .unwrap();
    assert_eq!(s, Shard { index: 4, count: 4 });
    // --array=0-6:2: ids 0, 2, 4, 6
    let s = ShardArg::Slurm
        .resolve(env(&[
            ("SLURM_ARRAY_TASK_ID", "6"),
            ("SLURM_ARRAY_TASK_STEP", "2"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ]))
        .unwrap();
    assert_eq!(s, Shard { index: 4, count: 4 });
    assert!(ShardArg::Slurm.resolve(env(&[])).is_err());
    assert!(
        ShardArg::Slurm
            .resolve(env(&[
                ("SLURM_ARRAY_TASK_ID", "5"),
                ("SLURM_ARRAY_TASK_COUNT", "3")
            ]))
            .is_err()
    );
    assert_eq!("slurm".parse::<ShardArg>(), Ok(ShardArg::Slurm));
    assert!("0/3".parse::<ShardArg>().is_err());
}
