//! winit's events: the window's first resume opens it, events from other threads (the watched
//! file, the grid worker, the catalogue's search) are taken in, window events go to egui first, and the loop sleeps
//! until a watched file's quiet period ends.

use std::time::Instant;

use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, ControlFlow};
use winit::window::WindowId;

use super::{App, UserEvent};
use crate::error::Error;

impl App {
    fn fail(&mut self, event_loop: &ActiveEventLoop, e: Error) {
        self.error = Some(e);
        event_loop.exit();
    }
}

impl ApplicationHandler<UserEvent> for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gfx.is_some() || self.error.is_some() {
            return;
        }
        if let Err(e) = self.init(event_loop) {
            self.fail(event_loop, e);
            return;
        }
        if let Some(g) = &self.gfx {
            g.window.request_redraw();
        }
    }

    fn user_event(&mut self, _event_loop: &ActiveEventLoop, event: UserEvent) {
        match event {
            UserEvent::FileChanged => self.poll_watch(),
            UserEvent::GridsComputed => self.take_grids(),
            UserEvent::CatalogueSearched => self.take_catalogue(),
            UserEvent::FillStep => self.take_fill(),
        }
        if let Some(g) = &self.gfx {
            g.window.request_redraw();
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(g) = &mut self.gfx else { return };
        let response = g.egui_state.on_window_event(&g.window, &event);
        // egui asks for a repaint after every event, RedrawRequested included: honouring that
        // one would redraw forever.
        if response.repaint && !matches!(event, WindowEvent::RedrawRequested) {
            g.window.request_redraw();
        }
        match event {
            WindowEvent::CloseRequested => {
                // Closing with unsaved edits asks once; a second close discards them.
                if self.model.can_save && self.model.state.is_modified() && !self.close_warned {
                    self.close_warned = true;
                    g.window.request_redraw();
                    self.status(
                        "unsaved light edits: Ctrl+S saves them; close again to discard",
                        true,
                    );
                } else {
                    event_loop.exit();
                }
            }
            WindowEvent::Resized(size) => {
                g.config.width = size.width.max(1);
                g.config.height = size.height.max(1);
                g.surface.configure(g.renderer.device(), &g.config);
                self.need_3d = true;
                g.window.request_redraw();
            }
            WindowEvent::RedrawRequested => {
                if let Err(e) = self.redraw(event_loop) {
                    self.fail(event_loop, e);
                }
            }
            _ => {}
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        // A change of the watched file may still be in its quiet period: come back for it.
        if let Some(d) = self.watched.as_ref().and_then(|w| w.deadline()) {
            if Instant::now() >= d {
                self.poll_watch();
                if let Some(g) = &self.gfx {
                    g.window.request_redraw();
                }
            } else {
                event_loop.set_control_flow(ControlFlow::WaitUntil(d));
                return;
            }
        }
        event_loop.set_control_flow(ControlFlow::Wait);
    }
}
