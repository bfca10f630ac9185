//! The GGRS side: the session configuration, the input predictor, and the
//! one function that fulfils GGRS's requests (save, load, advance) on a
//! [`Game`].

use crate::game::{Game, PadInput, PLAYERS};
use ggrs::{GgrsRequest, InputPredictor};
use std::net::SocketAddr;

/// The GGRS configuration of the game.
pub struct Rollback;

impl ggrs::Config for Rollback {
    /// One byte of buttons per player per frame.
    type Input = PadInput;
    /// Held buttons repeat; a kick does not.
    type InputPredictor = PredictHeld;
    /// A save state: the world's `save_state` bytes and the game's
    /// variables ([`Game::save_into`]). Its allocation is reused from the
    /// cell's previous save, so a session in steady state allocates nothing
    /// per frame for saves.
    type State = Vec<u8>;
    /// Peers are UDP addresses.
    type Address = SocketAddr;
}

/// "Repeat last" without the kick: buttons that are held (directions, tug)
/// usually still are a frame later, while a kick is a one-frame event, and
/// predicting a second kick would be wrong every time.
pub struct PredictHeld;

impl InputPredictor<PadInput> for PredictHeld {
    fn predict(previous: PadInput) -> PadInput {
        PadInput(previous.0 & !PadInput::KICK)
    }
}

/// Fulfils `requests` in order. `on_save(frame, checksum)` sees every save
/// (a peer keeps the checksums to report the confirmed final one).
///
/// # Panics
/// On a request GGRS never makes (a load of an empty cell, a save of a
/// frame other than the game's): those are bugs.
pub fn handle_requests(game: &mut Game, requests: Vec<GgrsRequest<Rollback>>, mut on_save: impl FnMut(i32, u128)) {
    for request in requests {
        match request {
            GgrsRequest::SaveGameState { cell, frame } => {
                assert_eq!(frame, game.vars.frame, "GGRS saves the current frame");
                // Reuse the buffer of the save this cell held before.
                let mut buf = cell.data().map(|mut old| std::mem::take(old.as_mut_dangerous())).unwrap_or_default();
                game.save_into(&mut buf);
                let checksum = game.checksum();
                on_save(frame, checksum);
                cell.save(frame, Some(buf), Some(checksum));
            }
            GgrsRequest::LoadGameState { cell, frame } => {
                let data = cell.data().expect("GGRS loads a saved frame");
                game.load_from(&data);
                drop(data);
                assert_eq!(game.vars.frame, frame, "the loaded state is of the frame GGRS names");
            }
            GgrsRequest::AdvanceFrame { inputs } => {
                let mut pads = [PadInput::default(); PLAYERS];
                for (pad, (input, _status)) in pads.iter_mut().zip(inputs) {
                    *pad = input;
                }
                game.advance(pads);
            }
        }
    }
}
