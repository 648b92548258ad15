//! Where `mgfmu export` takes each platform's binaries from, and what it
//! says when one is not built.

use mgfmu_import::binary::Platform;
use mgfmu_package::{Binaries, PackageError, Platforms};
use mgfmu_system::Kind;

#[test]
fn platform_lists_parse_and_unknown_names_are_refused() {
    assert_eq!(Platforms::parse("host").unwrap(), Platforms::Host);
    assert_eq!(
        Platforms::parse("win64, linux64,win64").unwrap(),
        Platforms::Built(vec![Platform::Win64, Platform::Linux64])
    );
    assert_eq!(Platforms::all(), Platforms::parse("linux64,win64,darwin64").unwrap());
    let e = Platforms::parse("linux64,win32").unwrap_err();
    assert!(matches!(&e, PackageError::UnknownPlatform(p) if p == "win32"), "{e}");
}

#[test]
fn a_platform_not_built_names_the_build_command_and_where_it_looked() {
    let empty = tempfile::tempdir().unwrap();
    let e = Binaries::built(&[Kind::Plant], &[Platform::Win64], Some(empty.path())).unwrap_err();
    let text = e.to_string();
    assert!(matches!(e, PackageError::PlatformNotBuilt { platform: Platform::Win64, .. }), "{text}");
    assert!(text.contains("scripts/build-fmus") && text.contains("--platforms host"), "{text}");
    let looked = empty.path().join("x86_64-pc-windows-gnu/release/mgfmu_plant_fmu.dll");
    assert!(text.contains(&looked.display().to_string()), "{text}");
}

#[test]
fn built_binaries_are_taken_from_each_target_folder() {
    let target = tempfile::tempdir().unwrap();
    for (folder, file) in [
        ("x86_64-unknown-linux-gnu", "libmgfmu_attack_fmu.so"),
        ("x86_64-apple-darwin", "libmgfmu_attack_fmu.dylib"),
        ("aarch64-apple-darwin", "libmgfmu_attack_fmu.dylib"),
    ] {
        let dir = target.path().join(folder).join("release");
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join(file), b"a binary").unwrap();
    }
    let platforms = [Platform::Linux64, Platform::Darwin64];
    assert!(Binaries::built(&[Kind::Attack], &platforms, Some(target.path())).is_ok());
    let e = Binaries::built(&[Kind::Attack, Kind::Plant], &platforms, Some(target.path())).unwrap_err();
    assert!(e.to_string().contains("libmgfmu_plant_fmu.so"), "{e}");
}
