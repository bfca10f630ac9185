//! The game's pieces: input, variables, save and load.

use smolpbd_netcode::game::{bot, Game, PadInput, Vars, PLAYERS};
use smolpbd_netcode::peer::reference;

#[test]
fn pad_input_is_one_byte_on_the_wire() {
    // GGRS serialises inputs with bincode 1.
    assert_eq!(std::mem::size_of::<PadInput>(), 1);
    let d = PadInput(PadInput::LEFT | PadInput::DOWN).direction();
    assert_eq!((d.x, d.y, d.z), (-1.0, 0.0, 1.0));
}

#[test]
fn vars_round_trip_through_their_encoding() {
    let v = Vars { frame: -3, cooldown: [4, 29], score: [1, 65535] };
    assert_eq!(Vars::decode(&v.encode()), v);
    assert_ne!(v.hash(), Vars::default().hash());
}

#[test]
fn load_after_save_restores_the_checksum_and_the_future() {
    let mut game = Game::new();
    let inputs = |f| core::array::from_fn::<_, PLAYERS, _>(|p| bot(3, p, f));
    for f in 0..40 {
        game.advance(inputs(f));
    }
    let mut buf = Vec::new();
    game.save_into(&mut buf);
    let saved = game.checksum();
    let mut ahead = Vec::new();
    for f in 40..80 {
        game.advance(inputs(f));
        ahead.push(game.checksum());
    }
    game.load_from(&buf);
    assert_eq!(game.checksum(), saved);
    for (f, want) in (40..80).zip(ahead) {
        game.advance(inputs(f));
        assert_eq!(game.checksum(), want, "frame {f}");
    }
}

#[test]
fn the_bot_is_a_pure_function_that_changes_its_buttons() {
    let a: Vec<_> = (0..300).map(|f| bot(7, 0, f)).collect();
    let b: Vec<_> = (0..300).map(|f| bot(7, 0, f)).collect();
    assert_eq!(a, b);
    let changes = a.windows(2).filter(|w| w[0] != w[1]).count();
    assert!((10..100).contains(&changes), "{changes} changes in 300 frames");
    assert!(a.iter().any(|i| i.has(PadInput::KICK)) && a.iter().any(|i| i.has(PadInput::TUG)));
    assert_ne!(a, (0..300).map(|f| bot(7, 1, f)).collect::<Vec<_>>());
}

#[test]
fn the_offline_run_is_reproducible_and_the_players_move_things() {
    assert_eq!(reference(7, 2, 120), reference(7, 2, 120));
    assert_ne!(reference(7, 2, 120), reference(7, 3, 120));
}
