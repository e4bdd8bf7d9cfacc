//! Every code block of the README works when a user copies it.
//!
//! The README is read with pulldown-cmark, and each fenced block is checked
//! by its language (a block of a language this file does not know fails, so
//! a new kind of example gets a check, or a reason, here):
//!
//! * `yaml`: parses (yaml-rust2, YAML 1.2), and is what the HTML comment
//!   `<!-- example: KIND -->` right before it says: `github-workflow` and
//!   `gitlab-ci` validate against the vendored JSON schemas in
//!   `tests/schemas/` (see its README), `kubernetes-job` has what a
//!   `batch/v1` Indexed Job needs;
//! * `bash`/`sh`: `bash -n`, and every `$VAR` is one `--shard auto` reads
//!   ([`casebook::shard::AUTO_VARIABLES`]), one of [`SCHEDULER_VARIABLES`],
//!   or set in the block; `<!-- example: slurm-script -->` marks the sbatch
//!   file, whose `--output` folder the README must create; a `kubectl
//!   --overrides` pod spec parses and has named containers with images and
//!   mounts of its volumes;
//! * `csv`: `casebook check` passes (or, after `<!-- example: csv-fails -->`,
//!   fails); a `;`-separated block carries its `# delimiter:` and
//!   `# decimal:` directives;
//! * `toml`: a user-solver declaration that `casebook solvers` reads;
//! * `python`: compiles (`python3`, skipped with a note when absent);
//!   `user_solver.rs` runs the User solvers section's declaration and worker
//!   together;
//! * `console`: each `$ casebook …` line is run in a temporary folder and
//!   prints what the block shows (trycmd-style: a line `…` stands for any
//!   number of lines, `[..]` within a line for any text). The comment before
//!   the block says how to set the folder up (see [`Setup`]);
//! * `text`: after `<!-- example: output … -->`, the start of what the
//!   comment's command prints (an error message, a line ending in `…`
//!   standing for any line that starts alike); others are prose (a grammar;
//!   two error messages are checked in `readme.rs`, one needs a workbook);
//! * `rust` blocks are source excerpts.
//!
//! `CASEBOOK_UPDATE_README=1 cargo test --test it readme_examples::` rewrites
//! the console blocks' outputs with what casebook prints, keeping their `…`
//! lines.
//!
//! The README's command table lists, per subcommand, exactly the options of
//! its `--help` (possible values included, read from the help): see
//! [`command_table_matches_help`].

use crate::common::{casebook, code, default_job, stderr, stdout};
use pulldown_cmark::{CodeBlockKind, Event, Options, Parser, Tag, TagEnd};
use serde_json::Value;
use std::collections::BTreeSet;
use std::path::Path;

/// Variables of a scheduler's environment that an example may use besides
/// the ones `--shard auto` reads: `SLURM_CPUS_PER_TASK`, which Slurm sets
/// from `--cpus-per-task`, gives `--jobs` the task's cores.
const SCHEDULER_VARIABLES: &[&str] = &["SLURM_CPUS_PER_TASK"];

fn readme_path() -> &'static str {
    concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")
}

fn readme() -> String {
    std::fs::read_to_string(readme_path()).unwrap()
}

/// One fenced code block of the README.
#[derive(Debug, Clone)]
struct Block {
    /// The first word of the info string (`yaml`, `csv`, …).
    lang: String,
    text: String,
    /// The 1-based line of the opening fence.
    line: usize,
    /// The text after `example:` of an HTML comment right before the block.
    example: Option<String>,
    /// Byte range of the block's content in the README (none: empty).
    content: Option<std::ops::Range<usize>>,
}

impl Block {
    fn kind(&self) -> Option<&str> {
        self.example
            .as_deref()
            .and_then(|e| e.split_whitespace().next())
    }

    fn at(&self) -> String {
        format!("README.md:{} (```{})", self.line, self.lang)
    }
}

fn blocks(md: &str) -> Vec<Block> {
    let mut out = Vec::new();
    let mut html = String::new();
    let mut pending: Option<String> = None;
    let mut current: Option<Block> = None;
    let mut in_html = false;
    for (event, range) in Parser::new_ext(md, Options::ENABLE_TABLES).into_offset_iter() {
        match event {
            Event::Start(Tag::HtmlBlock) => {
                in_html = true;
                html.clear();
            }
            Event::Html(t) if in_html => html.push_str(&t),
            Event::End(TagEnd::HtmlBlock) => {
                in_html = false;
                pending = html
                    .trim()
                    .strip_prefix("<!--")
                    .and_then(|c| c.strip_suffix("-->"))
                    .and_then(|c| c.trim().strip_prefix("example:"))
                    .map(|c| c.trim().to_string());
            }
            Event::Start(Tag::CodeBlock(CodeBlockKind::Fenced(info))) => {
                let line = md[..range.start].matches('\n').count() + 1;
                current = Some(Block {
                    lang: info.split_whitespace().next().unwrap_or("").to_string(),
                    text: String::new(),
                    line,
                    example: pending.take(),
                    content: None,
                });
            }
            Event::Text(t) => {
                if let Some(b) = current.as_mut() {
                    b.text.push_str(&t);
                    let start = b.content.as_ref().map_or(range.start, |c| c.start);
                    b.content = Some(start..range.end);
                }
            }
            Event::End(TagEnd::CodeBlock) => out.extend(current.take()),
            Event::Start(_) => pending = None,
            _ => {}
        }
    }
    out
}

fn blocks_of<'a>(all: &'a [Block], lang: &str) -> impl Iterator<Item = &'a Block> {
    all.iter().filter(move |b| b.lang == lang)
}

// ---------------------------------------------------------------- YAML

fn yaml_to_json(y: &yaml_rust2::Yaml) -> Result<Value, String> {
    use yaml_rust2::Yaml;
    Ok(match y {
        Yaml::Null => Value::Null,
        Yaml::Boolean(b) => Value::Bool(*b),
        Yaml::Integer(i) => Value::from(*i),
        Yaml::Real(s) => s
            .parse::<f64>()
            .ok()
            .and_then(serde_json::Number::from_f64)
            .map(Value::Number)
            .ok_or_else(|| format!("`{s}` is not a finite number"))?,
        Yaml::String(s) => Value::String(s.clone()),
        Yaml::Array(a) => Value::Array(a.iter().map(yaml_to_json).collect::<Result<_, _>>()?),
        Yaml::Hash(h) => {
            let mut map = serde_json::Map::new();
            for (k, v) in h {
                let key = match k {
                    Yaml::String(s) | Yaml::Real(s) => s.clone(),
                    Yaml::Integer(i) => i.to_string(),
                    Yaml::Boolean(b) => b.to_string(),
                    other => return Err(format!("a mapping key {other:?} is not a scalar")),
                };
                map.insert(key, yaml_to_json(v)?);
            }
            Value::Object(map)
        }
        Yaml::Alias(_) | Yaml::BadValue => return Err(format!("unsupported YAML node {y:?}")),
    })
}

/// The one document of a YAML text, as JSON.
fn parse_yaml(text: &str) -> Result<Value, String> {
    let docs = yaml_rust2::YamlLoader::load_from_str(text).map_err(|e| e.to_string())?;
    match docs.as_slice() {
        [doc] => yaml_to_json(doc),
        _ => Err(format!("{} YAML documents, expected one", docs.len())),
    }
}

/// A validator for a vendored schema of `tests/schemas/`.
fn schema(name: &str) -> jsonschema::Validator {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/schemas")
        .join(name);
    let text = std::fs::read_to_string(&path).unwrap();
    let schema: Value = serde_json::from_str(&text).unwrap();
    jsonschema::validator_for(&schema).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn validate(validator: &jsonschema::Validator, doc: &Value) -> Result<(), String> {
    let errors: Vec<String> = validator
        .iter_errors(doc)
        .map(|e| format!("at `{}`: {e}", e.instance_path()))
        .collect();
    if errors.is_empty() {
        Ok(())
    } else {
        Err(errors.join("\n"))
    }
}

/// What a GitHub Actions workflow needs beyond its schema.
fn github_workflow_semantics(doc: &Value) -> Result<(), String> {
    let jobs = doc["jobs"].as_object().ok_or("no jobs")?;
    for (name, job) in jobs {
        let steps = job["steps"].as_array().map(Vec::as_slice).unwrap_or(&[]);
        for step in steps {
            let uses = step["uses"].as_str().unwrap_or("");
            // deploy-pages refuses a job without the github-pages environment.
            if uses.starts_with("actions/deploy-pages@") {
                let env = &job["environment"];
                let env_name = env.as_str().or_else(|| env["name"].as_str());
                if env_name != Some("github-pages") {
                    return Err(format!(
                        "job `{name}` runs actions/deploy-pages without `environment: github-pages`"
                    ));
                }
            }
            // A fixed shard count N must be the matrix's size.
            let run = step["run"].as_str().unwrap_or("");
            if let Some(rest) = run.split("--shard ${{ matrix.").nth(1) {
                let (var, rest) = rest.split_once(" }}/").ok_or("a --shard K/N without /N")?;
                let n: usize = rest
                    .split_whitespace()
                    .next()
                    .and_then(|n| n.parse().ok())
                    .ok_or("--shard K/N with N not a number")?;
                let values = job["strategy"]["matrix"][var]
                    .as_array()
                    .ok_or_else(|| format!("job `{name}`: no matrix `{var}` for --shard"))?;
                if values.len() != n {
                    return Err(format!(
                        "job `{name}`: --shard …/{n} but matrix `{var}` has {} values",
                        values.len()
                    ));
                }
            }
        }
    }
    Ok(())
}

/// What a GitLab pipeline needs beyond its schema: a job with
/// `--shard auto` gets its index from `parallel:`.
fn gitlab_semantics(doc: &Value) -> Result<(), String> {
    for (name, job) in doc.as_object().ok_or("not a mapping")? {
        let script = job["script"].as_array().map(Vec::as_slice).unwrap_or(&[]);
        let auto = script
            .iter()
            .any(|l| l.as_str().is_some_and(|l| l.contains("--shard auto")));
        if auto && !job["parallel"].is_u64() {
            return Err(format!(
                "job `{name}` runs --shard auto without `parallel: N`"
            ));
        }
    }
    Ok(())
}

fn is_dns_label(s: &str) -> bool {
    !s.is_empty()
        && s.len() <= 63
        && s.bytes()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == b'-')
        && !s.starts_with('-')
        && !s.ends_with('-')
}

/// The Kubernetes Job variable `--shard auto` reads.
fn completion_index_variable() -> &'static str {
    let (_, vars) = casebook::shard::AUTO_VARIABLES
        .iter()
        .find(|(scheduler, _)| *scheduler == "Kubernetes")
        .expect("--shard auto reads a Kubernetes variable");
    vars[0]
}

/// The fields a `batch/v1` Indexed Job must have, and a command that gives
/// `--shard auto` the completion index and `--shards` the completions.
fn kubernetes_job(doc: &Value) -> Result<(), String> {
    let need_str = |v: &Value, what: &str| -> Result<String, String> {
        v.as_str()
            .filter(|s| !s.is_empty())
            .map(str::to_string)
            .ok_or_else(|| format!("`{what}` is missing or not a string"))
    };
    if doc["apiVersion"] != "batch/v1" || doc["kind"] != "Job" {
        return Err("not apiVersion batch/v1, kind Job".into());
    }
    let name = need_str(&doc["metadata"]["name"], "metadata.name")?;
    if !is_dns_label(&name) {
        return Err(format!("metadata.name `{name}` is not a DNS label"));
    }
    let spec = &doc["spec"];
    let pod = &spec["template"]["spec"];
    let restart = need_str(&pod["restartPolicy"], "spec.template.spec.restartPolicy")?;
    if restart != "Never" && restart != "OnFailure" {
        return Err(format!(
            "a Job's restartPolicy is Never or OnFailure, not {restart}"
        ));
    }
    if spec["completionMode"] != "Indexed" {
        return Err("spec.completionMode is not Indexed".into());
    }
    let completions = spec["completions"]
        .as_u64()
        .filter(|&n| n >= 1)
        .ok_or("an Indexed Job needs spec.completions ≥ 1")?;
    if let Some(p) = spec.get("parallelism")
        && p.as_u64().is_none_or(|p| p < 1)
    {
        return Err("spec.parallelism is not a whole number ≥ 1".into());
    }
    let volumes: BTreeSet<&str> = pod["volumes"]
        .as_array()
        .map(Vec::as_slice)
        .unwrap_or(&[])
        .iter()
        .filter_map(|v| v["name"].as_str())
        .collect();
    let containers = pod["containers"]
        .as_array()
        .filter(|c| !c.is_empty())
        .ok_or("spec.template.spec.containers is empty")?;
    let var = completion_index_variable();
    let mut shards_seen = false;
    for c in containers {
        let cname = need_str(&c["name"], "containers[].name")?;
        if !is_dns_label(&cname) {
            return Err(format!("container name `{cname}` is not a DNS label"));
        }
        need_str(&c["image"], "containers[].image")?;
        for m in c["volumeMounts"]
            .as_array()
            .map(Vec::as_slice)
            .unwrap_or(&[])
        {
            let v = need_str(&m["name"], "volumeMounts[].name")?;
            need_str(&m["mountPath"], "volumeMounts[].mountPath")?;
            if !volumes.contains(v.as_str()) {
                return Err(format!("volumeMount `{v}` names no volume of the pod"));
            }
        }
        let argv: Vec<&str> = ["command", "args"]
            .iter()
            .flat_map(|k| c[*k].as_array().map(Vec::as_slice).unwrap_or(&[]))
            .filter_map(Value::as_str)
            .collect();
        let line = argv.join(" ");
        if !line.contains("--shard auto") {
            continue;
        }
        shards_seen = true;
        let uses_var = line.contains(&format!("${var}")) || line.contains(&format!("${{{var}}}"));
        if !uses_var {
            return Err(format!(
                "container `{cname}` runs --shard auto but does not use ${var}"
            ));
        }
        // Kubernetes expands only $(VAR) in command and args: $VAR needs a shell.
        if !matches!(
            argv.as_slice(),
            ["sh" | "bash" | "/bin/sh" | "/bin/bash", "-c", ..]
        ) {
            return Err(format!("container `{cname}` uses ${var} outside `sh -c`"));
        }
        let n = line
            .split("--shards ")
            .nth(1)
            .and_then(|r| r.split_whitespace().next())
            .and_then(|n| n.parse::<u64>().ok())
            .ok_or_else(|| {
                format!("container `{cname}`: --shard auto on Kubernetes needs --shards N")
            })?;
        if n != completions {
            return Err(format!(
                "--shards {n} but spec.completions is {completions}"
            ));
        }
    }
    if !shards_seen {
        return Err("no container runs `casebook run … --shard auto`".into());
    }
    Ok(())
}

#[test]
fn yaml_blocks_parse_and_validate() {
    let all = blocks(&readme());
    let github = schema("github-workflow.json");
    let gitlab = schema("gitlab-ci.json");
    let mut kinds = Vec::new();
    for b in blocks_of(&all, "yaml") {
        let doc = parse_yaml(&b.text).unwrap_or_else(|e| panic!("{}: {e}", b.at()));
        let checked = match b.kind() {
            Some("github-workflow") => {
                validate(&github, &doc).and_then(|()| github_workflow_semantics(&doc))
            }
            Some("gitlab-ci") => validate(&gitlab, &doc).and_then(|()| gitlab_semantics(&doc)),
            Some("kubernetes-job") => kubernetes_job(&doc),
            other => Err(format!(
                "no `<!-- example: github-workflow|gitlab-ci|kubernetes-job -->` before it ({other:?})"
            )),
        };
        checked.unwrap_or_else(|e| panic!("{}:\n{e}", b.at()));
        kinds.push(b.kind().unwrap().to_string());
    }
    // The five job files of CI integration and Sharding.
    kinds.sort();
    assert_eq!(
        kinds,
        [
            "github-workflow",
            "github-workflow",
            "gitlab-ci",
            "gitlab-ci",
            "kubernetes-job"
        ]
    );
}

// ---------------------------------------------------------------- shell

/// `$NAME` and `${NAME}` in a shell text (not `$(…)`, `$1`, `$?`, `$$`).
fn shell_variables(text: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let b = text.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'$' {
            let brace = b.get(i + 1) == Some(&b'{');
            let start = i + 1 + usize::from(brace);
            let mut j = start;
            while j < b.len() && (b[j].is_ascii_alphanumeric() || b[j] == b'_') {
                j += 1;
            }
            if j > start && !b[start].is_ascii_digit() {
                out.insert(text[start..j].to_string());
            }
            i = j.max(i + 1);
        } else {
            i += 1;
        }
    }
    out
}

/// Names a shell text assigns (`name=…` at the start of a command).
fn shell_assignments(text: &str) -> BTreeSet<String> {
    text.lines()
        .filter_map(|l| {
            let l = l.trim_start();
            let (name, _) = l.split_once('=')?;
            (!name.is_empty() && name.bytes().all(|c| c.is_ascii_alphanumeric() || c == b'_'))
                .then(|| name.to_string())
        })
        .collect()
}

/// Every variable of a shell block is set in it, read by `--shard auto`, or
/// one of the scheduler's variables this file names.
fn shell_variables_known(text: &str) -> Result<(), String> {
    let assigned = shell_assignments(text);
    let known: BTreeSet<&str> = casebook::shard::AUTO_VARIABLES
        .iter()
        .flat_map(|(_, v)| v.iter().copied())
        .chain(SCHEDULER_VARIABLES.iter().copied())
        .collect();
    let unknown: Vec<String> = shell_variables(text)
        .into_iter()
        .filter(|v| !assigned.contains(v) && !known.contains(v.as_str()))
        .collect();
    if unknown.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "uses {unknown:?}, which neither --shard auto reads (casebook::shard::AUTO_VARIABLES) nor the block sets"
        ))
    }
}

/// `bash -n` on a text: `None` when bash is not installed.
fn bash_syntax(text: &str) -> Option<Result<(), String>> {
    let t = tempfile::tempdir().unwrap();
    let f = t.path().join("block.sh");
    std::fs::write(&f, text).unwrap();
    let o = match std::process::Command::new("bash")
        .arg("-n")
        .arg(&f)
        .output()
    {
        Ok(o) => o,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return None,
        Err(e) => panic!("bash: {e}"),
    };
    Some(if o.status.success() {
        Ok(())
    } else {
        Err(stderr(&o))
    })
}

/// The folders of a Slurm script's `#SBATCH --output`/`--error` paths, which
/// Slurm does not create: `shards/%a.log` → `shards`.
fn sbatch_output_folders(script: &str) -> Vec<String> {
    script
        .lines()
        .filter_map(|l| l.strip_prefix("#SBATCH"))
        .filter_map(|l| {
            let l = l.trim();
            l.strip_prefix("--output=")
                .or_else(|| l.strip_prefix("--error="))
                .or_else(|| l.strip_prefix("-o "))
                .or_else(|| l.strip_prefix("-e "))
        })
        .filter_map(|p| p.trim().rsplit_once('/').map(|(dir, _)| dir.to_string()))
        .collect()
}

/// A Slurm script: `--shard auto` with no `--shards` (the array gives the
/// count), and each `--output` folder made by `mkdir -p` before an `sbatch`
/// in one of `others` (the README's other shell blocks).
fn slurm_script(script: &str, others: &[&str]) -> Result<(), String> {
    if !script.starts_with("#!") {
        return Err("an sbatch script starts with #!".into());
    }
    if !script.contains("#SBATCH --array=") {
        return Err("no #SBATCH --array= (a job array gives --shard auto its index)".into());
    }
    if !script.contains("--shard auto") || script.contains("--shards") {
        return Err("runs no `--shard auto`, or gives --shards (Slurm gives the count)".into());
    }
    for dir in sbatch_output_folders(script) {
        let made = others.iter().any(|o| {
            let mkdir = o.find(&format!("mkdir -p {dir}"));
            let sbatch = o.find("sbatch ");
            matches!((mkdir, sbatch), (Some(m), Some(s)) if m < s)
        });
        if !made {
            return Err(format!(
                "#SBATCH writes into `{dir}/`, which Slurm does not create: no `mkdir -p {dir}` before `sbatch`"
            ));
        }
    }
    Ok(())
}

/// The pod spec of each `kubectl … --overrides='JSON'` of a shell block: it
/// parses, each container has a name and an image, and its mounts name
/// volumes of the pod.
fn kubectl_overrides(text: &str) -> Result<usize, String> {
    let mut seen = 0;
    for part in text.split("--overrides='").skip(1) {
        let json = part.split('\'').next().unwrap_or("");
        let doc: Value =
            serde_json::from_str(json).map_err(|e| format!("--overrides is not JSON: {e}"))?;
        let pod = &doc["spec"];
        let volumes: BTreeSet<&str> = pod["volumes"]
            .as_array()
            .map(Vec::as_slice)
            .unwrap_or(&[])
            .iter()
            .filter_map(|v| v["name"].as_str())
            .collect();
        let containers = pod["containers"]
            .as_array()
            .filter(|c| !c.is_empty())
            .ok_or("--overrides has no spec.containers")?;
        for c in containers {
            let name = c["name"].as_str().filter(|n| is_dns_label(n));
            if name.is_none() || c["image"].as_str().is_none_or(str::is_empty) {
                return Err(format!(
                    "--overrides: a container without a name or an image: {c}"
                ));
            }
            for m in c["volumeMounts"]
                .as_array()
                .map(Vec::as_slice)
                .unwrap_or(&[])
            {
                let v = m["name"].as_str().unwrap_or("");
                if !volumes.contains(v) || m["mountPath"].as_str().is_none() {
                    return Err(format!("--overrides: mount {m} names no volume of the pod"));
                }
            }
        }
        seen += 1;
    }
    Ok(seen)
}

#[test]
fn shell_blocks_are_valid_and_use_known_variables() {
    let all = blocks(&readme());
    let shell: Vec<&Block> = all
        .iter()
        .filter(|b| b.lang == "bash" || b.lang == "sh")
        .collect();
    assert!(shell.len() >= 4, "{shell:?}");
    let mut bash_missing = false;
    let mut overrides = 0;
    for b in &shell {
        overrides += kubectl_overrides(&b.text).unwrap_or_else(|e| panic!("{}: {e}", b.at()));
        match bash_syntax(&b.text) {
            Some(r) => r.unwrap_or_else(|e| panic!("{}: bash -n: {e}", b.at())),
            None => bash_missing = true,
        }
        shell_variables_known(&b.text).unwrap_or_else(|e| panic!("{}: {e}", b.at()));
    }
    assert_eq!(
        overrides, 1,
        "the Kubernetes merge's kubectl run --overrides"
    );
    if bash_missing {
        eprintln!("SKIPPED: `bash -n` on the README's shell blocks: bash is not installed");
    }
    let scripts: Vec<&&Block> = shell
        .iter()
        .filter(|b| b.kind() == Some("slurm-script"))
        .collect();
    assert_eq!(scripts.len(), 1, "one <!-- example: slurm-script -->");
    let others: Vec<&str> = shell
        .iter()
        .filter(|b| b.kind() != Some("slurm-script"))
        .map(|b| b.text.as_str())
        .collect();
    slurm_script(&scripts[0].text, &others).unwrap_or_else(|e| panic!("{}: {e}", scripts[0].at()));
}

/// The README's scheduler table names the variables `--shard auto` reads.
#[test]
fn scheduler_table_names_the_variables_read() {
    let md = readme();
    let start = md
        .find("| scheduler | variables read |")
        .expect("README has the scheduler table");
    let table: String = md[start..]
        .lines()
        .take_while(|l| l.starts_with('|'))
        .collect::<Vec<_>>()
        .join("\n");
    for (scheduler, vars) in casebook::shard::AUTO_VARIABLES {
        let row = table
            .lines()
            .find(|l| l.starts_with(&format!("| {scheduler}")))
            .unwrap_or_else(|| panic!("no row for {scheduler}:\n{table}"));
        let cell = row.split(" | ").nth(1).unwrap();
        let named: BTreeSet<String> = cell
            .split('`')
            .skip(1)
            .step_by(2)
            .filter(|w| w.chars().all(|c| c.is_ascii_uppercase() || c == '_'))
            .map(str::to_string)
            .collect();
        let read: BTreeSet<String> = vars.iter().map(|v| v.to_string()).collect();
        assert_eq!(named, read, "{scheduler}: {row}");
    }
}

// ---------------------------------------------------------------- CSV

/// A `;`-separated block says so, and its decimal mark, in directives.
fn european_directives(csv: &str) -> Result<(), String> {
    let header = csv
        .lines()
        .find(|l| !l.starts_with('#') && !l.trim().is_empty())
        .ok_or("no header line")?;
    let semicolons = header.contains(';') && !header.contains(',');
    let has = |d: &str| csv.lines().any(|l| l.starts_with(d));
    if semicolons && !(has("# delimiter: ;") && has("# decimal:")) {
        return Err(
            "a `;`-separated matrix carries `# delimiter: ;` and `# decimal: ,` (or `.`)".into(),
        );
    }
    Ok(())
}

/// `casebook check` on a matrix text: exit code and what it printed.
fn check_matrix(csv: &str) -> (i32, String) {
    let t = tempfile::tempdir().unwrap();
    std::fs::write(t.path().join("example.csv"), csv).unwrap();
    let o = casebook(t.path(), &["check", "example.csv"]);
    (code(&o), format!("{}{}", stdout(&o), stderr(&o)))
}

#[test]
fn csv_blocks_pass_check() {
    let all = blocks(&readme());
    let csv: Vec<&Block> = blocks_of(&all, "csv").collect();
    assert!(csv.len() >= 4, "{csv:?}");
    for b in csv {
        european_directives(&b.text).unwrap_or_else(|e| panic!("{}: {e}", b.at()));
        let (status, printed) = check_matrix(&b.text);
        match b.kind() {
            None => assert_eq!(status, 0, "{}: casebook check:\n{printed}", b.at()),
            Some("csv-fails") => assert_eq!(status, 2, "{}: should fail:\n{printed}", b.at()),
            Some(k) => panic!("{}: unknown example kind `{k}`", b.at()),
        }
        assert!(
            !printed.contains("warning"),
            "{}: casebook check warns:\n{printed}",
            b.at()
        );
    }
}

// ---------------------------------------------------------------- TOML, Python

#[test]
fn toml_blocks_are_solver_declarations_casebook_reads() {
    let all = blocks(&readme());
    let toml: Vec<&Block> = blocks_of(&all, "toml").collect();
    assert!(!toml.is_empty());
    for b in toml {
        let t = tempfile::tempdir().unwrap();
        std::fs::write(t.path().join("example.solver.toml"), &b.text).unwrap();
        let name = b
            .text
            .lines()
            .find_map(|l| l.strip_prefix("name = \""))
            .and_then(|l| l.split('"').next())
            .unwrap_or_else(|| panic!("{}: no name = \"…\"", b.at()));
        let o = casebook(
            t.path(),
            &["solvers", name, "--solvers", "example.solver.toml"],
        );
        assert_eq!(code(&o), 0, "{}: {}", b.at(), stderr(&o));
    }
}

#[test]
fn python_blocks_compile() {
    let all = blocks(&readme());
    for b in blocks_of(&all, "python") {
        let o = std::process::Command::new("python3")
            .args([
                "-c",
                "import sys; compile(sys.stdin.read(), 'block', 'exec')",
            ])
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .and_then(|mut c| {
                use std::io::Write;
                c.stdin.take().unwrap().write_all(b.text.as_bytes())?;
                c.wait_with_output()
            });
        match o {
            Ok(o) => assert!(o.status.success(), "{}: {}", b.at(), stderr(&o)),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                eprintln!("SKIPPED: {}: python3 is not installed", b.at());
            }
            Err(e) => panic!("python3: {e}"),
        }
    }
}

/// Every block is of a language this file checks, or knows to be prose, and
/// every `<!-- example: … -->` comment stands right before a block.
#[test]
fn every_block_has_a_check() {
    let md = readme();
    let marked = blocks(&md).iter().filter(|b| b.example.is_some()).count();
    assert_eq!(
        md.matches("<!-- example:").count(),
        marked,
        "an <!-- example: … --> comment is not right before a code block"
    );
    for b in blocks(&md) {
        assert!(
            [
                "yaml", "bash", "sh", "csv", "toml", "python", "console", "text", "rust"
            ]
            .contains(&b.lang.as_str()),
            "{}: no check for this language in readme_examples.rs",
            b.at()
        );
    }
}

// ---------------------------------------------------------------- console

/// Whether `actual` is what `expected` shows: line by line, a line `…`
/// matching any number of lines and `[..]` any text within a line.
fn output_matches(expected: &str, actual: &str) -> bool {
    let exp: Vec<&str> = expected.lines().collect();
    let act: Vec<&str> = actual.lines().collect();
    fn go(exp: &[&str], act: &[&str]) -> bool {
        match exp.split_first() {
            None => act.is_empty(),
            Some((e, rest)) if e.trim() == "…" => (0..=act.len()).any(|k| go(rest, &act[k..])),
            Some((e, rest)) => act
                .split_first()
                .is_some_and(|(a, arest)| line_matches(e, a) && go(rest, arest)),
        }
    }
    go(&exp, &act)
}

fn line_matches(expected: &str, actual: &str) -> bool {
    let expected = expected.trim_end();
    let actual = actual.trim_end();
    let mut parts = expected.split("[..]");
    let first = parts.next().unwrap_or("");
    let Some(mut rest) = actual.strip_prefix(first) else {
        return false;
    };
    let parts: Vec<&str> = parts.collect();
    if parts.is_empty() {
        return rest.is_empty();
    }
    for (i, p) in parts.iter().enumerate() {
        if i + 1 == parts.len() {
            return rest.ends_with(p);
        }
        match rest.find(p) {
            Some(at) => rest = &rest[at + p.len()..],
            None => return false,
        }
    }
    unreachable!()
}

/// `expected` with its lines brought up to date from `actual`: lines that
/// match stay (wildcards included), a `…` line stays and absorbs the actual
/// lines up to the next line that matches the line after it, new lines are
/// inserted before a line printed later, a line no longer printed is
/// dropped, and any other line is replaced by the actual one.
fn updated_output(expected: &str, actual: &str) -> String {
    let exp: Vec<&str> = expected.lines().collect();
    let act: Vec<&str> = actual.lines().collect();
    let (mut i, mut j) = (0, 0);
    let mut out = Vec::new();
    while i < exp.len() {
        let e = exp[i];
        if e.trim() == "…" {
            out.push(e.to_string());
            match exp.get(i + 1) {
                Some(next) => {
                    while j < act.len() && !line_matches(next, act[j]) {
                        j += 1;
                    }
                }
                None => j = act.len(),
            }
        } else if j < act.len() {
            let later = (!e.trim().is_empty())
                .then(|| (j + 1..act.len()).find(|&k| line_matches(e, act[k])))
                .flatten();
            if line_matches(e, act[j]) {
                out.push(e.to_string());
                j += 1;
            } else if let Some(k) = later {
                // Lines casebook now prints before this one.
                out.extend(act[j..k].iter().map(|l| l.to_string()));
                out.push(e.to_string());
                j = k + 1;
            } else if exp
                .get(i + 1)
                .is_some_and(|next| line_matches(next, act[j]))
            {
                // A line casebook no longer prints.
            } else {
                out.push(act[j].to_string());
                j += 1;
            }
        }
        i += 1;
    }
    out.extend(act[j..].iter().map(|l| l.to_string()));
    let mut s = out.join("\n");
    s.push('\n');
    s
}

/// The words of a shown command line: whitespace-separated, a `#` word
/// starting a comment, `'…'` and `"…"` quoting.
fn command_words(line: &str) -> Vec<String> {
    let mut words = Vec::new();
    let mut word = String::new();
    let mut in_word = false;
    let mut quote: Option<char> = None;
    for c in line.chars() {
        match (quote, c) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), c) => word.push(c),
            (None, '\'' | '"') => {
                quote = Some(c);
                in_word = true;
            }
            (None, '#') if !in_word => break,
            (None, c) if c.is_whitespace() => {
                if in_word {
                    words.push(std::mem::take(&mut word));
                    in_word = false;
                }
            }
            (None, c) => {
                word.push(c);
                in_word = true;
            }
        }
    }
    if in_word {
        words.push(word);
    }
    words
}

/// How an example's folder is made, from the lines of its
/// `<!-- example: console|output … -->` comment after the first: the folder
/// starts with a copy of the bundled `inputs/`, then each line in order is
/// `$ casebook ARGS` (run there; the default job, `casebook` or
/// `casebook -o reports` on unchanged inputs, is the shared one of
/// `common::default_job`), `edit FILE: OLD => NEW` (replace the one
/// occurrence of OLD in FILE), `write FILE` (the file is the lines after it
/// indented by two spaces, without them) or `exit: N` (the shown command's
/// exit code; default 0). In an `output` example the last `$ casebook` is
/// the command whose output the block shows.
#[derive(Debug, Default)]
struct Setup {
    steps: Vec<Step>,
    exit: i32,
}

#[derive(Debug)]
enum Step {
    Run(Vec<String>),
    Edit {
        file: String,
        old: String,
        new: String,
    },
    Write {
        file: String,
        content: String,
    },
}

fn setup_of(example: &str) -> Setup {
    let mut s = Setup::default();
    for raw in example.lines().skip(1) {
        if let (Some(Step::Write { content, .. }), Some(l)) =
            (s.steps.last_mut(), raw.strip_prefix("  "))
        {
            content.push_str(l);
            content.push('\n');
            continue;
        }
        let line = raw.trim();
        if line.is_empty() {
            continue;
        }
        if let Some(file) = line.strip_prefix("write ") {
            s.steps.push(Step::Write {
                file: file.into(),
                content: String::new(),
            });
        } else if let Some(cmd) = line.strip_prefix("$ ") {
            s.steps.push(Step::Run(command_words(cmd)));
        } else if let Some(edit) = line.strip_prefix("edit ") {
            let (file, change) = edit.split_once(": ").expect("edit FILE: OLD => NEW");
            let (old, new) = change.split_once(" => ").expect("edit FILE: OLD => NEW");
            s.steps.push(Step::Edit {
                file: file.into(),
                old: old.into(),
                new: new.into(),
            });
        } else if let Some(n) = line.strip_prefix("exit: ") {
            s.exit = n.parse().expect("exit: N");
        } else {
            panic!(
                "example setup: `{line}` is not `$ casebook …`, `edit …`, `write …` or `exit: N`"
            );
        }
    }
    s
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let p = e.unwrap().path();
        let dst = to.join(p.file_name().unwrap());
        if p.is_dir() {
            copy_dir(&p, &dst);
        } else {
            std::fs::copy(&p, dst).unwrap();
        }
    }
}

/// Makes an example's folder by its setup: the folder, and the output of
/// the last `$ casebook` step (whose exit code is checked by the caller when
/// `last_is_shown`; any other step's must be 0 or 1).
fn run_setup(
    b: &Block,
    setup: &Setup,
    last_is_shown: bool,
) -> (tempfile::TempDir, Option<std::process::Output>) {
    let t = tempfile::tempdir().unwrap();
    let dir = t.path();
    copy_dir(&crate::common::bundled_inputs(), &dir.join("inputs"));
    let mut edited = false;
    let mut last = None;
    let runs = setup
        .steps
        .iter()
        .filter(|s| matches!(s, Step::Run(_)))
        .count();
    let mut run = 0;
    for step in &setup.steps {
        match step {
            Step::Run(words) => {
                run += 1;
                assert_eq!(words[0], "casebook", "{}: setup runs casebook only", b.at());
                let args: Vec<&str> = words[1..].iter().map(String::as_str).collect();
                if !edited && (args.is_empty() || args == ["-o", "reports"]) {
                    copy_dir(&default_job().reports(), &dir.join("reports"));
                    continue;
                }
                let o = casebook(dir, &args);
                assert!(
                    (last_is_shown && run == runs) || code(&o) <= 1,
                    "{}: setup `{}`: {}",
                    b.at(),
                    words.join(" "),
                    stderr(&o)
                );
                last = Some(o);
            }
            Step::Write { file, content } => {
                let p = dir.join(file);
                std::fs::create_dir_all(p.parent().unwrap()).unwrap();
                std::fs::write(&p, content).unwrap();
                edited = true;
            }
            Step::Edit { file, old, new } => {
                let p = dir.join(file);
                let text = std::fs::read_to_string(&p).unwrap();
                assert_eq!(
                    text.matches(old.as_str()).count(),
                    1,
                    "{}: edit {file}",
                    b.at()
                );
                std::fs::write(&p, text.replacen(old.as_str(), new, 1)).unwrap();
                edited = true;
            }
        }
    }
    (t, last)
}

/// Runs a console block's commands after its setup; the output of each
/// command (stdout, then stderr) after its `$` line, as the block would show.
fn run_console(b: &Block) -> String {
    let setup = setup_of(b.example.as_deref().unwrap_or("console"));
    let (t, _) = run_setup(b, &setup, false);
    let dir = t.path();
    let mut shown = String::new();
    for line in b.text.lines() {
        let Some(cmd) = line.strip_prefix("$ ") else {
            continue;
        };
        let words = command_words(cmd);
        assert_eq!(
            words[0],
            "casebook",
            "{}: a console block runs casebook",
            b.at()
        );
        let args: Vec<&str> = words[1..].iter().map(String::as_str).collect();
        let o = casebook(dir, &args);
        assert_eq!(
            code(&o),
            setup.exit,
            "{}: `{cmd}` exit code:\n{}{}",
            b.at(),
            stdout(&o),
            stderr(&o)
        );
        shown.push_str(line);
        shown.push('\n');
        shown.push_str(&stdout(&o));
        shown.push_str(&stderr(&o));
    }
    shown
}

#[test]
fn console_blocks_print_what_they_show() {
    let md = readme();
    let all = blocks(&md);
    let console: Vec<&Block> = blocks_of(&all, "console").collect();
    assert!(!console.is_empty());
    let update = std::env::var_os("CASEBOOK_UPDATE_README").is_some();
    let mut updated = md.clone();
    let mut stale = Vec::new();
    // From the last block up, so that earlier byte ranges stay valid.
    for b in console.iter().rev() {
        assert_eq!(
            b.kind(),
            Some("console"),
            "{}: needs <!-- example: console -->",
            b.at()
        );
        let actual = run_console(b);
        if output_matches(&b.text, &actual) {
            continue;
        }
        if update {
            let range = b.content.clone().expect("a console block shows a command");
            assert_eq!(
                md[range.clone()],
                b.text,
                "{}: an indented block is updated by hand",
                b.at()
            );
            updated.replace_range(range, &updated_output(&b.text, &actual));
        } else {
            stale.push(format!(
                "{}:\nREADME:\n{}\nprinted:\n{actual}",
                b.at(),
                b.text
            ));
        }
    }
    if update && updated != md {
        std::fs::write(readme_path(), updated).unwrap();
    }
    assert!(
        stale.is_empty(),
        "{}\nupdate with CASEBOOK_UPDATE_README=1 cargo test --test it readme_examples::",
        stale.join("\n\n")
    );
}

/// Whether `actual` starts with the lines of `expected`: each line as in a
/// console block (`[..]` any text), and a line ending in `…` standing for
/// any line that starts with the text before it.
fn output_starts_with(expected: &str, actual: &str) -> bool {
    let exp: Vec<&str> = expected.lines().collect();
    let act: Vec<&str> = actual.lines().collect();
    exp.len() <= act.len()
        && exp
            .iter()
            .zip(&act)
            .all(|(e, a)| match e.trim_end().strip_suffix('…') {
                Some(start) => a.starts_with(start),
                None => line_matches(e, a),
            })
}

/// A ```text block after `<!-- example: output … -->` is the start of what
/// the comment's last command prints (see [`Setup`]).
#[test]
fn text_outputs_are_what_casebook_prints() {
    let all = blocks(&readme());
    let outputs: Vec<&Block> = blocks_of(&all, "text")
        .filter(|b| b.kind() == Some("output"))
        .collect();
    assert!(outputs.len() >= 2, "{outputs:?}");
    for b in outputs {
        let setup = setup_of(b.example.as_deref().unwrap());
        let (_t, o) = run_setup(b, &setup, true);
        let o = o.unwrap_or_else(|| panic!("{}: an output example runs a command", b.at()));
        let printed = format!("{}{}", stdout(&o), stderr(&o));
        assert_eq!(code(&o), setup.exit, "{}: exit code:\n{printed}", b.at());
        assert!(
            output_starts_with(&b.text, &printed),
            "{}:\nREADME:\n{}\nprinted:\n{printed}",
            b.at(),
            b.text
        );
    }
}

// ---------------------------------------------------------------- --help

/// An option in `--help`: its long and short names, aliases and possible
/// values.
#[derive(Debug, Default, Clone, PartialEq)]
struct HelpOption {
    long: Option<String>,
    short: Option<String>,
    aliases: Vec<String>,
    values: Vec<String>,
}

impl HelpOption {
    fn name(&self) -> String {
        self.long
            .clone()
            .or_else(|| self.short.clone())
            .unwrap_or_default()
    }

    fn is_named(&self, flag: &str) -> bool {
        self.long.as_deref() == Some(flag)
            || self.short.as_deref() == Some(flag)
            || self.aliases.iter().any(|a| a == flag)
    }
}

/// The options of a clap `--help` text (short or long form).
fn help_options(help: &str) -> Vec<HelpOption> {
    let mut out: Vec<HelpOption> = Vec::new();
    let mut in_values = false;
    for line in help.lines() {
        let t = line.trim_start();
        let indent = line.len() - t.len();
        if (2..=6).contains(&indent) && t.starts_with('-') {
            in_values = false;
            let mut o = HelpOption::default();
            let spec = t.split("  ").next().unwrap_or(t);
            for word in spec.split([',', ' ']).filter(|w| w.starts_with('-')) {
                if word.starts_with("--") {
                    o.long = Some(word.to_string());
                } else {
                    o.short = Some(word.to_string());
                }
            }
            out.push(o);
        } else if let Some(o) = out.last_mut() {
            if t.starts_with("Possible values:") {
                in_values = true;
            } else if in_values && let Some(v) = t.strip_prefix("- ") {
                o.values
                    .push(v.split(':').next().unwrap_or(v).trim().to_string());
            } else if t.is_empty() || !t.starts_with("- ") {
                in_values = false;
            }
            for (key, values) in [
                ("[possible values: ", true),
                ("[aliases: ", false),
                ("[alias: ", false),
            ] {
                if let Some(rest) = line.split(key).nth(1) {
                    let list = rest.split(']').next().unwrap_or("");
                    let into = if values {
                        &mut o.values
                    } else {
                        &mut o.aliases
                    };
                    into.extend(list.split(", ").map(|v| v.trim().to_string()));
                }
            }
        }
        if !t.is_empty() && indent == 0 && !t.starts_with('-') {
            in_values = false;
        }
    }
    out
}

/// The subcommands `casebook --help` lists (without `help`).
fn help_subcommands(help: &str) -> Vec<String> {
    help.lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|c| *c != "help")
        .map(str::to_string)
        .collect()
}

/// A `casebook …` of the command table's first column (a row may show two):
/// the subcommands it is about and the flags it shows, each with the word
/// after it (its value, if any).
#[derive(Debug)]
struct TableRow {
    subcommands: Vec<String>,
    flags: Vec<(String, Option<String>)>,
    text: String,
}

/// The `casebook …` commands of the README's `## Commands` table, from the
/// first cell of each row: `[run]` (or none) is `run`, `run\|check` both.
fn command_table(md: &str) -> Vec<TableRow> {
    let start = md.find("## Commands\n").expect("README has ## Commands");
    let mut rows = Vec::new();
    for line in md[start..]
        .lines()
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .skip(2)
    {
        // The first cell: up to the first ` | ` outside backticks.
        let mut cell = String::new();
        let mut tick = false;
        let mut prev = ' ';
        for c in line[1..].chars() {
            if c == '`' {
                tick = !tick;
            }
            if c == '|' && !tick && prev != '\\' {
                break;
            }
            cell.push(c);
            prev = c;
        }
        let cell = cell.replace("\\|", "|");
        for code in cell.split('`').skip(1).step_by(2) {
            let words: Vec<&str> = code.split_whitespace().collect();
            if words.first() != Some(&"casebook") {
                continue;
            }
            let mut subcommands = Vec::new();
            let mut flags = Vec::new();
            let sub = words.get(1).copied().unwrap_or("");
            let trimmed = sub.trim_matches(|c| c == '[' || c == ']');
            if trimmed.starts_with('-') || trimmed.is_empty() || trimmed.ends_with('…') {
                subcommands.push("run".to_string());
            } else {
                subcommands.extend(trimmed.split('|').map(str::to_string));
            }
            let clean = |w: &str| {
                w.trim_matches(|c| c == '[' || c == ']' || c == '…')
                    .to_string()
            };
            for (i, w) in words.iter().enumerate() {
                let w = clean(w);
                if w.starts_with('-') {
                    let value = words
                        .get(i + 1)
                        .map(|v| clean(v))
                        .filter(|v| !v.starts_with('-') && !v.is_empty());
                    flags.push((w, value));
                }
            }
            rows.push(TableRow {
                subcommands,
                flags,
                text: code.to_string(),
            });
        }
    }
    rows
}

/// Options the table need not list. (The global options, which every
/// subcommand's help shows, are listed with `run` and optional elsewhere.)
const EXEMPT: &[&str] = &["--help", "--version"];

/// The table and the helps agree: per subcommand, every option of its
/// `--help` is in its rows (by long or short name; a global option in the
/// `run` rows), every flag of its rows is an option of its `--help`, and a
/// flag with possible values shows exactly them, `A|B|C`.
fn compare_table_with_help(
    rows: &[TableRow],
    helps: &[(String, Vec<HelpOption>)],
) -> Result<(), String> {
    let mut problems = Vec::new();
    let global: Vec<String> = helps
        .first()
        .map(|(_, opts)| {
            opts.iter()
                .filter(|o| helps.iter().all(|(_, h)| h.contains(o)))
                .map(HelpOption::name)
                .collect()
        })
        .unwrap_or_default();
    for row in rows {
        for s in &row.subcommands {
            if !helps.iter().any(|(h, _)| h == s) {
                problems.push(format!(
                    "the table names `casebook {s}`, which --help does not list"
                ));
            }
        }
    }
    for (sub, options) in helps {
        let mine: Vec<&TableRow> = rows
            .iter()
            .filter(|r| r.subcommands.contains(sub))
            .collect();
        if mine.is_empty() {
            problems.push(format!("`casebook {sub}` has no row in the command table"));
            continue;
        }
        let shown: Vec<&(String, Option<String>)> = mine.iter().flat_map(|r| &r.flags).collect();
        for o in options {
            let name = o.name();
            if EXEMPT.contains(&name.as_str()) || (global.contains(&name) && sub != "run") {
                continue;
            }
            let listed: Vec<&&(String, Option<String>)> =
                shown.iter().filter(|(f, _)| o.is_named(f)).collect();
            if listed.is_empty() {
                problems.push(format!(
                    "`casebook {sub} --help` has {name}, which the command table does not list"
                ));
            }
            if !o.values.is_empty() {
                let want = o.values.join("|");
                for (f, v) in listed {
                    if v.as_deref() != Some(want.as_str()) {
                        problems.push(format!(
                            "the command table shows `{f} {}` for `casebook {sub}`; its --help says `{f} {want}`",
                            v.as_deref().unwrap_or("")
                        ));
                    }
                }
            }
        }
        for (f, _) in shown {
            if !options.iter().any(|o| o.is_named(f)) {
                problems.push(format!(
                    "the command table lists {f} for `casebook {sub}`, which its --help does not have"
                ));
            }
        }
    }
    if problems.is_empty() {
        Ok(())
    } else {
        let rows: Vec<&str> = rows.iter().map(|r| r.text.as_str()).collect();
        Err(format!(
            "{}\n\nthe table:\n{}",
            problems.join("\n"),
            rows.join("\n")
        ))
    }
}

fn help_of(args: &[&str]) -> String {
    let t = tempfile::tempdir().unwrap();
    let o = casebook(t.path(), args);
    assert_eq!(code(&o), 0, "casebook {args:?}: {}", stderr(&o));
    stdout(&o)
}

#[test]
fn command_table_matches_help() {
    let subcommands = help_subcommands(&help_of(&["--help"]));
    assert!(subcommands.len() >= 5, "{subcommands:?}");
    let helps: Vec<(String, Vec<HelpOption>)> = subcommands
        .iter()
        .map(|s| (s.clone(), help_options(&help_of(&[s, "--help"]))))
        .collect();
    for (s, o) in &helps {
        assert!(o.iter().any(|o| o.is_named("--help")), "{s}: {o:?}");
    }
    compare_table_with_help(&command_table(&readme()), &helps).unwrap();
}

// ---------------------------------------------------------------- each check can fail

mod negative {
    use super::*;

    /// The README's sharding workflow as it was before issue 28.
    const BROKEN_SHARD_WORKFLOW: &str = "jobs:
  shard:
    strategy: { matrix: { k: [1, 2, 3, 4] } }
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - run: cargo run --release -- run big/ --shard ${{ matrix.k }}/4 -o shard${{ matrix.k }}
      - uses: actions/upload-artifact@v4
        with: { name: shard${{ matrix.k }}, path: shard${{ matrix.k }} }
";

    #[test]
    fn the_old_shard_workflow_does_not_parse() {
        let e = parse_yaml(BROKEN_SHARD_WORKFLOW).unwrap_err();
        assert!(e.contains("line 9"), "{e}");
    }

    fn readme_yaml(kind: &str) -> String {
        blocks(&readme())
            .into_iter()
            .find(|b| b.kind() == Some(kind))
            .unwrap()
            .text
    }

    #[test]
    fn schemas_refuse_what_the_services_refuse() {
        let github = schema("github-workflow.json");
        // No `on:` (the old sharding workflow, once quoted, had none).
        let doc = parse_yaml(&BROKEN_SHARD_WORKFLOW.replace(
            "with: { name: shard${{ matrix.k }}, path: shard${{ matrix.k }} }",
            "with: { name: \"shard${{ matrix.k }}\", path: \"shard${{ matrix.k }}\" }",
        ))
        .unwrap();
        let e = validate(&github, &doc).unwrap_err();
        assert!(e.contains("\"on\" is a required property"), "{e}");
        let ok = parse_yaml(&readme_yaml("github-workflow")).unwrap();
        validate(&github, &ok).unwrap();
        let mut bad = ok.clone();
        bad["jobs"]["report"]["runs_on"] = bad["jobs"]["report"]["runs-on"].take();
        bad["jobs"]["report"]
            .as_object_mut()
            .unwrap()
            .remove("runs-on");
        assert!(validate(&github, &bad).is_err());

        let gitlab = schema("gitlab-ci.json");
        let ok = parse_yaml(&readme_yaml("gitlab-ci")).unwrap();
        validate(&gitlab, &ok).unwrap();
        let mut bad = ok.clone();
        bad["casebook"]["scripts"] = bad["casebook"]["script"].take();
        bad["casebook"].as_object_mut().unwrap().remove("script");
        assert!(validate(&gitlab, &bad).is_err());
        let mut bad = ok;
        bad["casebook"]["artifacts"]["when"] = "sometimes".into();
        assert!(validate(&gitlab, &bad).is_err());
    }

    #[test]
    fn semantic_checks_fail_on_broken_jobs() {
        let ok = parse_yaml(&readme_yaml("github-workflow")).unwrap();
        github_workflow_semantics(&ok).unwrap();
        let mut bad = ok;
        bad["jobs"]["deploy"]
            .as_object_mut()
            .unwrap()
            .remove("environment");
        assert!(
            github_workflow_semantics(&bad)
                .unwrap_err()
                .contains("github-pages")
        );

        let shards = blocks(&readme())
            .into_iter()
            .filter(|b| b.kind() == Some("github-workflow"))
            .nth(1)
            .unwrap()
            .text;
        let ok = parse_yaml(&shards).unwrap();
        github_workflow_semantics(&ok).unwrap();
        let bad = parse_yaml(&shards.replace("k: [1, 2, 3, 4]", "k: [1, 2, 3]")).unwrap();
        assert!(
            github_workflow_semantics(&bad)
                .unwrap_err()
                .contains("3 values")
        );

        let sharded = blocks(&readme())
            .into_iter()
            .filter(|b| b.kind() == Some("gitlab-ci"))
            .nth(1)
            .unwrap()
            .text;
        gitlab_semantics(&parse_yaml(&sharded).unwrap()).unwrap();
        let bad = parse_yaml(&sharded.replace("  parallel: 4\n", "")).unwrap();
        assert!(gitlab_semantics(&bad).unwrap_err().contains("parallel"));
    }

    #[test]
    fn kubernetes_checks_fail_on_broken_jobs() {
        let text = readme_yaml("kubernetes-job");
        kubernetes_job(&parse_yaml(&text).unwrap()).unwrap();
        let broken = |from: &str, to: &str| {
            assert!(text.contains(from), "{from}");
            kubernetes_job(&parse_yaml(&text.replace(from, to)).unwrap()).unwrap_err()
        };
        assert!(broken("restartPolicy: Never", "restartPolicy: Always").contains("restartPolicy"));
        assert!(broken("image: ", "imagee: ").contains("image"));
        assert!(broken("- name: casebook\n", "- nam: casebook\n").contains("name"));
        assert!(
            broken("completionMode: Indexed", "completionMode: NonIndexed").contains("Indexed")
        );
        assert!(broken("--shards 8", "--shards 4").contains("completions"));
        assert!(broken("$JOB_COMPLETION_INDEX", "$JOB_INDEX").contains("JOB_COMPLETION_INDEX"));
        assert!(broken("[\"sh\", \"-c\", ", "[").contains("sh -c"));
        assert!(broken("{ name: data, mountPath", "{ name: dat, mountPath").contains("volume"));
        assert!(broken("kind: Job", "kind: Pod").contains("Job"));
    }

    #[test]
    fn shell_checks_fail_on_broken_scripts() {
        if let Some(r) = bash_syntax("if true; then echo\n") {
            assert!(r.is_err());
        }
        assert!(bash_syntax("echo \"$SLURM_ARRAY_TASK_ID\"\n").is_none_or(|r| r.is_ok()));
        shell_variables_known("srun casebook run --jobs \"$SLURM_CPUS_PER_TASK\"\n").unwrap();
        shell_variables_known("id=$(sbatch x)\necho \"$id\" ${SLURM_ARRAY_TASK_ID}\n").unwrap();
        let e = shell_variables_known("srun casebook -o \"shards/$SLURM_ARRAY_JOB_ID\"\n");
        assert!(e.unwrap_err().contains("SLURM_ARRAY_JOB_ID"));
        assert!(shell_variables_known("echo ${SLURM_JOB_ID}").is_err());
        assert_eq!(
            shell_variables("a $A ${B} $(c) $1 $? \\$"),
            ["A".to_string(), "B".to_string()].into()
        );

        let pod = r#"kubectl run m --overrides='{"spec":{"containers":[{"name":"m","image":"i","volumeMounts":[{"name":"data","mountPath":"/data"}]}],"volumes":[{"name":"data"}]}}'"#;
        assert_eq!(kubectl_overrides(pod), Ok(1));
        assert!(
            kubectl_overrides(&pod.replace("}}'", "}'"))
                .unwrap_err()
                .contains("JSON")
        );
        assert!(kubectl_overrides(&pod.replace(r#""image":"i","#, "")).is_err());
        let e = kubectl_overrides(&pod.replace(r#"{"name":"data"}"#, r#"{"name":"dat"}"#));
        assert!(e.unwrap_err().contains("names no volume"));

        let script = "#!/bin/bash\n#SBATCH --array=1-8\n#SBATCH --output=shards/%a.log\nsrun casebook run big/ --shard auto -o shards/1\n";
        let submit = "mkdir -p shards\njobid=$(sbatch --parsable shards.sbatch)\n";
        slurm_script(script, &[submit]).unwrap();
        let e = slurm_script(script, &["jobid=$(sbatch --parsable shards.sbatch)\n"]);
        assert!(e.unwrap_err().contains("mkdir -p shards"));
        assert!(slurm_script(&script.replace("--shard auto", "--shard 1/8"), &[submit]).is_err());
        assert!(slurm_script(&script.replace("#SBATCH --array=1-8\n", ""), &[submit]).is_err());
    }

    #[test]
    fn csv_checks_fail_on_broken_matrices() {
        let (status, printed) = check_matrix("case,solver,n\na,parachute.linaer,2\n");
        assert_eq!(status, 2, "{printed}");
        let european = "case;solver;n;tf_T\na;parachute.linear;2;0,5\n";
        assert!(european_directives(european).is_err());
        let declared = format!("# delimiter: ;\n# decimal: ,\n{european}");
        european_directives(&declared).unwrap();
        assert_eq!(check_matrix(&declared).0, 0);
    }

    #[test]
    fn console_matching_and_update() {
        assert!(output_matches("a\nb\n", "a\nb\n"));
        assert!(!output_matches("a\nb\n", "a\nc\n"));
        assert!(!output_matches("a\n", "a\nb\n"));
        assert!(output_matches("a\n  …\nd\n", "a\nb\nc\nd\n"));
        assert!(output_matches("a\n…\nd\n", "a\nd\n"));
        assert!(!output_matches("a\n…\nd\n", "a\nb\n"));
        assert!(output_matches("took [..] s\n", "took 1.5 s\n"));
        assert!(!output_matches("took [..] s\n", "took 1.5 ms\n"));
        assert!(output_matches(
            "[..]/reports [..]\n",
            "/tmp/x/reports (3)\n"
        ));
        assert_eq!(
            updated_output("a\n  …\nd\nold\n", "a\nb\nc\nd\nnew\nmore\n"),
            "a\n  …\nd\nnew\nmore\n"
        );
        // A new first line and a blank one; a line gone.
        assert_eq!(
            updated_output("$ x\nb\nc\n", "$ x\nnew\n\nb\nc\n"),
            "$ x\nnew\n\nb\nc\n"
        );
        assert_eq!(updated_output("a\ngone\nc\n", "a\nc\n"), "a\nc\n");
        assert_eq!(
            command_words("casebook diff reports fresh   # a comment"),
            ["casebook", "diff", "reports", "fresh"]
        );
        assert_eq!(command_words("x 'a b' \"#c\""), ["x", "a b", "#c"]);
        assert!(output_starts_with(
            "e\n  = help: known: a, …\n",
            "e\n  = help: known: a, b\nmore\n"
        ));
        assert!(!output_starts_with(
            "e\n  = help: known: a, …\n",
            "e\n  = help: known: b\n"
        ));
        assert!(!output_starts_with("e\nf\n", "e\n"));
        assert!(!output_starts_with("e …x\n", "e …y\n"));
        let s = setup_of("output\nwrite a.csv\n  x,y\n    z\n$ casebook check a.csv\nexit: 2\n");
        assert_eq!(s.exit, 2);
        assert!(
            matches!(&s.steps[0], Step::Write { file, content } if file == "a.csv" && content == "x,y\n  z\n")
        );
        assert!(matches!(&s.steps[1], Step::Run(w) if w.len() == 3));
    }

    const HELP: &str = "\
Usage: casebook run [OPTIONS] [PATHS]...

Options:
  -o, --output <OUTPUT>
          Output folder

          [default: reports]

      --units <UNITS>
          Units

          [default: si]
          [possible values: si, us]

      --rows <N>
          Rows [default: 10] [aliases: --limit]

      --strict
          A failed claim
  -h, --help
          Print help (see a summary with '-h')
";

    #[test]
    fn help_parsing_and_table_comparison() {
        let opts = help_options(HELP);
        assert_eq!(opts.len(), 5, "{opts:?}");
        assert_eq!(opts[0].short.as_deref(), Some("-o"));
        assert_eq!(opts[1].values, ["si", "us"]);
        assert_eq!(opts[2].aliases, ["--limit"]);
        // Values as a list, as clap writes them when the values have docs.
        let listed = help_options(
            "Options:\n      --units <UNITS>\n          Units\n\n          Possible values:\n          - auto: as the matrix says\n          - si:   SI\n          - us:   US customary\n\n  -h, --help\n          Print help\n",
        );
        assert_eq!(listed[0].values, ["auto", "si", "us"]);
        assert_eq!(listed.len(), 2);

        let helps = vec![("run".to_string(), opts)];
        let table = |row: &str| {
            command_table(&format!(
                "## Commands\n\n| command | what |\n|---|---|\n| `{row}` | it |\n"
            ))
        };
        compare_table_with_help(
            &table("casebook [run] [-o DIR] [--units si\\|us] [--rows N] [--strict]"),
            &helps,
        )
        .unwrap();
        // The alias counts as the option.
        compare_table_with_help(
            &table("casebook [run] [-o DIR] [--units si\\|us] [--limit N] [--strict]"),
            &helps,
        )
        .unwrap();
        let e = compare_table_with_help(
            &table("casebook [run] [-o DIR] [--units si\\|us] [--strict]"),
            &helps,
        )
        .unwrap_err();
        assert!(
            e.contains("--rows, which the command table does not list"),
            "{e}"
        );
        let e = compare_table_with_help(
            &table("casebook [run] [-o DIR] [--units si\\|us] [--rows N] [--strict] [--fast]"),
            &helps,
        )
        .unwrap_err();
        assert!(e.contains("--fast"), "{e}");
        let e = compare_table_with_help(
            &table("casebook [run] [-o DIR] [--units si] [--rows N] [--strict]"),
            &helps,
        )
        .unwrap_err();
        assert!(e.contains("--units si|us"), "{e}");
        let e = compare_table_with_help(
            &table("casebook check [-o DIR] [--units si\\|us] [--rows N] [--strict]"),
            &helps,
        )
        .unwrap_err();
        assert!(e.contains("`casebook run` has no row"), "{e}");
    }
}
