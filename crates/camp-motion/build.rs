//! With the `sdp` feature, Clarabel's PSD cone calls BLAS and LAPACK: link the system OpenBLAS.
fn main() {
    println!("cargo:rerun-if-env-changed=CARGO_FEATURE_SDP");
    if std::env::var_os("CARGO_FEATURE_SDP").is_some() {
        println!("cargo:rustc-link-lib=dylib=openblas");
    }
}
