//! The shaders the pipelines are built from (the sources compiled into the binary) parse
//! and validate with naga, the compiler wgpu uses, and have the entry points the pipelines
//! name (`render/gpu.rs`: `vs_main`, `fs_main`); every WGSL file in `shaders/` is one of
//! them.
#![cfg(feature = "gui")]

use naga::ShaderStage;

#[test]
fn the_compiled_in_shaders_validate_with_their_entry_points() {
    let shaders = [
        ("lines.wgsl", pathtune::render::lines::SHADER),
        ("ui_meshes.wgsl", pathtune::render::ui_meshes::SHADER),
        ("solids.wgsl", pathtune::render::solids::SHADER),
        ("composite.wgsl", pathtune::render::solids::COMPOSITE_SHADER),
    ];
    for (name, source) in shaders {
        let module = naga::front::wgsl::parse_str(source)
            .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(source)));
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::empty(),
        )
        .validate(&module)
        .unwrap_or_else(|e| panic!("{name}: {e:?}"));
        for (entry, stage) in [
            ("vs_main", ShaderStage::Vertex),
            ("fs_main", ShaderStage::Fragment),
        ] {
            assert!(
                module
                    .entry_points
                    .iter()
                    .any(|e| e.name == entry && e.stage == stage),
                "{name}: no {stage:?} entry point {entry}"
            );
        }
    }
    // No WGSL file in shaders/ is left out of the binary.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) == Some("wgsl") {
            let file = path.file_name().unwrap().to_string_lossy().into_owned();
            assert!(
                shaders.iter().any(|(name, _)| *name == file),
                "{file} is in shaders/ but no pipeline compiles it"
            );
        }
    }
}
